using System;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tests.Tracing;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class PictureToleranceTests
{
    [Fact]
    public void EveryRayOfAFilmRowLandsWithinATenthOfAPixelOfItsTightSolution()
    {
        // A frame of the 2015 path at the film's 1600 x 1200 (r = 130): its middle row runs through the sky, the disc
        // and the shadow's edge on both sides. Each pixel's ray at the picture's tolerance against itself at 1e-12.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 4648, 25);
        var camera = new Camera(scene, 1600, 1200);
        double tolerance = camera.Tolerance, pixel = PictureTolerance.SmallestPixel(scene, 1600, 1200);
        Assert.InRange(tolerance, 1e-7, 1e-5);
        TraceBounds bounds = camera.Bounds(TraceSettings.Default);
        var loose = TraceSettings.Default with { Tolerance = tolerance };
        var tight = TraceSettings.Default with { Tolerance = 1e-12 };
        int escaped = 0, disc = 0;
        for (int x = 0; x < 1600; x += 4)
        {
            RayStart start = camera.RayThrough(x + 0.5, 600.5).Start;
            RayResult a = RayTracer.Trace(start, bounds, loose), b = RayTracer.Trace(start, bounds, tight);
            Assert.Equal(b.Outcome, a.Outcome);
            if (b.Outcome == RayOutcome.Escaped)
            {
                escaped++;
                Assert.True(Rays.AngleBetween(a, b) <= PictureTolerance.PixelFraction * pixel, $"pixel {x}: the sky direction is off by {Rays.AngleBetween(a, b) / pixel:F3} pixels");
            }
            else if (b.Outcome == RayOutcome.Disc)
            {
                // On the disc, a tenth of the pixel's footprint there, at least as far off as the disc is from the camera.
                disc++;
                double miss = Math.Sqrt(((a.R - b.R) * (a.R - b.R)) + (b.R * b.R * (a.Phi - b.Phi) * (a.Phi - b.Phi)));
                Assert.True(miss <= PictureTolerance.PixelFraction * pixel * (scene.ViewDistance - b.R), $"pixel {x}: the disc point is off by {miss:E2} M");
            }
        }

        Assert.True(escaped > 50 && disc > 50, $"{escaped} sky and {disc} disc rays in the row");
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
