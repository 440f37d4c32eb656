using System;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class PredictiveControlTests
{
    [Fact]
    public void ARayGetsThePredictiveControlExactlyWhenItsPeriapsisIsOutsideTenM()
    {
        // Schwarzschild, camera at r = 600: a photon of impact parameter b turns at the largest root of
        // r^3 - b^2 r + 2 b^2 = 0, r_p = (2 b / sqrt 3) cos(arccos(-3 sqrt 3 / b) / 3), and falls in when b < 3 sqrt 3.
        // The proof must say yes exactly where r_p > 10 (b > 11.18), away from the boundary itself.
        var scene = new SceneDescription { Spin = 0, ViewDistance = 600, FieldOfView = 8 };
        var camera = new Camera(scene, 96, 72);
        int inside = 0, outside = 0;
        for (int y = 0; y < 72; y += 3)
        {
            for (int x = 0; x < 96; x += 3)
            {
                RayStart start = camera.RayThrough(x + 0.5, y + 0.5).Start;
                double b = Math.Sqrt(start.Constants.Lambda2 + start.Constants.Eta);
                double periapsis = b > 3 * Math.Sqrt(3) ? 2 * b / Math.Sqrt(3) * Math.Cos(Math.Acos(-3 * Math.Sqrt(3) / b) / 3) : 0;
                if (Math.Abs(periapsis - RayTracer.PredictiveRadius) < 0.01)
                {
                    continue;
                }

                bool expected = periapsis > RayTracer.PredictiveRadius;
                Assert.True(expected == RayTracer.StaysOutside(start), $"b = {b:R}, periapsis {periapsis:R}");
                inside += expected ? 0 : 1;
                outside += expected ? 1 : 0;
            }
        }

        // The field holds both kinds, the shadow's rays and those that turn inside 10 M among them.
        Assert.True(inside > 20 && outside > 20, $"{inside} inside, {outside} outside");
    }

    [Fact]
    public void FarRaysOfTheFilmsFirstFrameAreRarelyRejected()
    {
        // The plain control rejected about one trial in four on these rays (6.1 a ray), as their error per unit step
        // doubled from one step to the next while they fell toward their periapses; the trend's cap leaves about 2.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 0, 25);
        var camera = new Camera(scene, 1600, 1200);
        TraceSettings settings = camera.Settings;
        TraceBounds bounds = camera.Bounds(settings);
        long rejected = 0, rays = 0;
        for (int j = 0; j < 12; j++)
        {
            for (int i = 0; i < 16; i++)
            {
                RayStart start = camera.RayThrough((i * 100) + 50.5, (j * 100) + 50.5).Start;
                Assert.True(RayTracer.StaysOutside(start));
                rejected += RayTracer.Trace(start, bounds, settings).RejectedSteps;
                rays++;
            }
        }

        Assert.True(rejected <= 2.5 * rays, $"{(double)rejected / rays:F2} rejections a ray");
    }
}
