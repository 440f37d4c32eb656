using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Numerics;

public class StepControlTests
{
    [Fact]
    public void TheFactorIsThePiLawItsDocumentationStates()
    {
        // Safety x err^(-3/16) x previous^(1/16), against the library's pow (the square roots must not drift from it).
        var random = new Random(316);
        for (int i = 0; i < 20_000; i++)
        {
            double err = Math.Pow(10, -9.9 * random.NextDouble());
            double previous = StepControl.PreviousError(Math.Pow(10, -5 * random.NextDouble()));
            double law = StepControl.Safety * Math.Pow(err, -3.0 / 16) * Math.Pow(previous, 1.0 / 16);
            Assert.True(Math.Abs(StepControl.Factor(err, previous) - law) <= 1e-14 * law, $"err {err:R}, previous {previous:R}: {StepControl.Factor(err, previous):R}, the law {law:R}");
        }
    }

    [Fact]
    public void GrowthIsClampedAndNeverGrowsRightAfterARejection()
    {
        Assert.Equal(StepControl.MaxGrowth, StepControl.Growth(StepControl.Factor(0, StepControl.PreviousErrorFloor), false));
        Assert.Equal(1.0, StepControl.Growth(StepControl.Factor(0, StepControl.PreviousErrorFloor), true));
        Assert.Equal(StepControl.MinGrowth, StepControl.Growth(0.01, false));

        // An error of 1 after one of 1e-4 (the error shot up): the step shrinks, to 0.9 x 1e-4^(1/16) = 0.506.
        Assert.Equal(0.9 * Math.Pow(1e-4, 1.0 / 16), StepControl.Growth(StepControl.Factor(1, 1e-4), false), 12);
        Assert.Equal(StepControl.PreviousErrorFloor, StepControl.PreviousError(1e-9));
        Assert.Equal(0.25, StepControl.PreviousError(0.25));
    }

    [Fact]
    public void ASkyRayNearingItsPeriapsisHasFewRejectedSteps()
    {
        // A 2015-path sky ray whose error grows step by step until the periapsis: the plain factor Safety x err^(-1/5)
        // grew each step just past what the next could pass (8 rejected trials for 19 accepted steps). The PI
        // controller sees the trend.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 4648, 25);
        var camera = new Camera(scene, 1600, 1200);
        var settings = TraceSettings.Default with { Tolerance = camera.Tolerance };
        RayResult result = RayTracer.Trace(camera.RayThrough(100, 100).Start, camera.Bounds(settings), settings);
        Assert.Equal(RayOutcome.Escaped, result.Outcome);
        Assert.True(result.RejectedSteps * 5 <= result.Steps, $"{result.RejectedSteps} rejected trials for {result.Steps} accepted steps");
    }
}
