using System;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tests.Tracing;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class PictureToleranceTests
{
    [Theory]
    [InlineData(4648, 600, 50)]
    [InlineData(0, 400, 0)]
    [InlineData(0, 620, 0)]
    public void EveryRayOfAFilmRowLandsWithinATenthOfAPixelOfItsTightSolution(int frame, int row, int minDisc)
    {
        // Rows of frames of the 2015 path at the film's 1600 x 1200. Frame 4648 (r = 130): its middle row runs through
        // the sky, the disc and the shadow's edge on both sides. Frame 0 (r = 600): its rows reach impact parameters
        // of 270 at the edges, whose errors grow with b (one such ray landed 0.14 pixel off at one tolerance for all).
        // Each pixel's ray at its own tolerance from the picture against itself at 1e-12.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), frame, 25);
        var camera = new Camera(scene, 1600, 1200);
        double tolerance = camera.Tolerance, pixel = PictureTolerance.SmallestPixel(scene, 1600, 1200);
        Assert.InRange(tolerance, 1e-7, 1e-5);
        TraceSettings loose = camera.Settings;
        TraceBounds bounds = camera.Bounds(loose);
        var tight = TraceSettings.Default with { Tolerance = 1e-12 };
        int escaped = 0, disc = 0, wide = 0;
        for (int x = 0; x < 1600; x += 4)
        {
            RayStart start = camera.RayThrough(x + 1.5, row + 0.5).Start;
            wide += loose.ToleranceFor(start) < tolerance ? 1 : 0;
            RayResult a = RayTracer.Trace(start, bounds, loose), b = RayTracer.Trace(start, bounds, tight);
            Assert.Equal(b.Outcome, a.Outcome);
            if (b.Outcome == RayOutcome.Escaped)
            {
                escaped++;
                Assert.True(Rays.AngleBetween(a, b) <= PictureTolerance.PixelFraction * pixel, $"pixel {x + 1}: the sky direction is off by {Rays.AngleBetween(a, b) / pixel:F3} pixels");
            }
            else if (b.Outcome == RayOutcome.Disc)
            {
                // On the disc, a tenth of the pixel's footprint there, at least as far off as the disc is from the camera.
                disc++;
                double miss = Math.Sqrt(((a.R - b.R) * (a.R - b.R)) + (b.R * b.R * (a.Phi - b.Phi) * (a.Phi - b.Phi)));
                Assert.True(miss <= PictureTolerance.PixelFraction * pixel * (scene.ViewDistance - b.R), $"pixel {x + 1}: the disc point is off by {miss:E2} M");
            }
        }

        Assert.True(escaped > 50 && disc >= minDisc, $"{escaped} sky and {disc} disc rays in the row");
        Assert.True(frame != 0 || wide > 100, $"only {wide} rays of frame 0's row are wide");
    }

    [Fact]
    public void WideRaysGetATighterToleranceInProportionToTheirImpactParameter()
    {
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 0, 25);
        TraceSettings settings = new Camera(scene, 1600, 1200).Settings;
        Assert.Equal(PictureTolerance.ImpactScale, settings.ImpactScale);
        var near = new RayRequest(0.9, 600, 80, 3, 4).Start();
        var wide = new RayRequest(0.9, 600, 80, 0, 2 * PictureTolerance.ImpactScale).Start();
        var huge = new RayRequest(0.9, 1e9, 80, 0, 1e8).Start();
        Assert.Equal(settings.Tolerance, settings.ToleranceFor(near));
        double b = Math.Sqrt(wide.Constants.Lambda2 + wide.Constants.Eta);
        Assert.Equal(settings.Tolerance * PictureTolerance.ImpactScale / b, settings.ToleranceFor(wide), 1e-15);
        Assert.InRange(b, 2 * PictureTolerance.ImpactScale * 0.99, 2 * PictureTolerance.ImpactScale * 1.01);
        Assert.Equal(PictureTolerance.Tightest, settings.ToleranceFor(huge));

        // A given tolerance is every ray's, in a scene or in a trace request.
        TraceSettings given = new Camera(scene with { Tolerance = 1e-7 }, 1600, 1200).Settings;
        Assert.Equal(1e-7, given.ToleranceFor(wide));
        Assert.Equal(3e-8, settings.WithTolerance(3e-8).ToleranceFor(wide));
    }

    [Fact]
    public void TheToleranceFollowsThePixelAndAGivenOneWins()
    {
        var scene = new SceneDescription { FieldOfView = 60 };
        double small = PictureTolerance.For(scene, 3200, 2400), large = PictureTolerance.For(scene, 1600, 1200);
        Assert.Equal(2, large / small, 1e-9);
        Assert.Equal(PictureTolerance.Loosest, PictureTolerance.For(scene, 16, 12));
        Assert.Equal(PictureTolerance.Tightest, PictureTolerance.For(scene with { FieldOfView = 1e-6 }, 100_000, 1000));
        Assert.Equal(3e-8, new Camera(scene with { Tolerance = 3e-8 }, 1600, 1200).Tolerance);
        Assert.Equal(large, new Camera(scene, 1600, 1200).Tolerance);

        var values = new ParameterValues();
        Assert.Null(Parameters.Tolerance.TryApply(values, "auto"));
        Assert.Null(values.Scene.Tolerance);
        Assert.Null(Parameters.Tolerance.TryApply(values, "1e-7"));
        Assert.Equal(1e-7, values.Scene.Tolerance);
        Assert.Equal("auto", Parameters.Tolerance.DefaultText());
    }
}
