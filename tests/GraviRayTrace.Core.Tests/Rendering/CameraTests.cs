using System;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class CameraTests
{
    [Fact]
    public void AFarCameraSeesBardeensImagePlane()
    {
        // Far from the hole the ZAMO frame is flat: a pixel at angle psi right of centre has alpha = r0 sin(psi),
        // and one above has beta = r0 sin(psi) (Bardeen's definition of the image plane).
        double r0 = 1e7;
        var scene = new SceneDescription { Spin = 0.9, ViewDistance = r0, ViewInclination = 60, FieldOfView = 2e-4 };
        var camera = new Camera(scene, 100, 100);
        double tanHalf = Math.Tan(scene.HalfFieldOfView);
        PixelRay right = camera.RayThrough(100, 50);
        PixelRay up = camera.RayThrough(50, 0);
        double psi = Math.Atan(tanHalf);
        Assert.Equal(r0 * Math.Sin(psi), right.Alpha, 1e-5 * r0 * psi);
        Assert.Equal(0, right.Beta, 1e-9);
        Assert.Equal(r0 * Math.Sin(psi), up.Beta, 1e-5 * r0 * psi);
        Assert.Equal(0, up.Alpha, 1e-9);
        Assert.Equal(1, right.Energy, 1e-6);
    }

    [Fact]
    public void The2015FramingPutsTheApertureRatioOnTheTangent()
    {
        // A far camera sees flat space: the image edge at angle psi has alpha = r0 sin(psi). With the 2015 framing
        // tan(psi) = 0.02 r0 / A; with ours psi = 0.02 r0 / A. Here 0.02 r0 / A = 0.4.
        double r0 = 1e7, aperture = 0.02 * r0 / 0.4;
        var angle = new SceneDescription { Spin = 0.5, ViewDistance = r0, ViewInclination = 70, FieldOfView = null, CameraAperture = aperture };
        var tangent = angle with { Framing2015 = true };
        PixelRay edgeAngle = new Camera(angle, 200, 100).RayThrough(200, 50);
        PixelRay edgeTangent = new Camera(tangent, 200, 100).RayThrough(200, 50);
        Assert.Equal(r0 * Math.Sin(0.4), edgeAngle.Alpha, 1e-6 * r0);
        Assert.Equal(r0 * 0.4 / Math.Sqrt(1 + (0.4 * 0.4)), edgeTangent.Alpha, 1e-6 * r0);
        Assert.Equal(Math.Atan(0.4), tangent.HalfFieldOfView, 1e-15);

        // Any aperture frames below 180 degrees in the 2015 framing, so only ours can be refused.
        Assert.Null(Parameters.Validate(tangent with { ViewDistance = 600, CameraAperture = 1 }));
        Assert.NotNull(Parameters.Validate(angle with { ViewDistance = 600, CameraAperture = 1 }));
    }

    [Fact]
    public void EveryPixelIsATraceableRay()
    {
        var scene = new SceneDescription();
        var camera = new Camera(scene, 32, 24);
        for (int y = 0; y < 24; y += 3)
        {
            for (int x = 0; x < 32; x += 3)
            {
                PixelRay ray = camera.RayThrough(x + 0.5, y + 0.5);
                Assert.Null(camera.RequestFor(ray).Validate(TraceSettings.Default));

                // Its photon satisfies the null condition at the camera: R(r0) >= 0 (else Validate fails) and
                // Theta(theta0) = beta^2, with E > 0.
                Assert.True(ray.Energy > 0);
            }
        }
    }

    [Fact]
    public void APixelsRequestTracesItsRayBitForBit()
    {
        // The renderer traces the camera's start directly; the trace contract's request for the same pixel (the
        // command printed for a bad pixel) must give the very same bits, up to where the renderer ends a ray it has
        // proven to fall in (the contract traces on to the horizon): such a ray is a horizon in both, never bad.
        var scene = new SceneDescription();
        var camera = new Camera(scene, 32, 24);
        TraceBounds bounds = camera.Bounds(TraceSettings.Default);
        int captured = 0;
        for (int y = 0; y < 24; y += 5)
        {
            for (int x = 0; x < 32; x += 5)
            {
                PixelRay ray = camera.RayThrough(x + 0.5, y + 0.5);
                RayResult direct = RayTracer.Trace(ray.Start, bounds, camera.Settings);
                RayResult viaRequest = RayTracer.Trace(camera.RequestFor(ray), TraceSettings.Default);
                if (bounds.HorizonU(ray.Start.Constants, ray.Start.Distance) != bounds.UStop && direct.Outcome == RayOutcome.Horizon)
                {
                    captured++;
                    Assert.Equal(RayOutcome.Horizon, viaRequest.Outcome);
                    Assert.True(viaRequest.Steps > direct.Steps);
                    continue;
                }

                Assert.Equal(direct, viaRequest);
            }
        }

        Assert.InRange(captured, 1, 34);
    }

    [Fact]
    public void TiltRollsTheImage()
    {
        var level = new Camera(new SceneDescription(), 40, 40);
        var rolled = new Camera(new SceneDescription { CameraTilt = 90 }, 40, 40);
        PixelRay a = level.RayThrough(30, 20);
        PixelRay b = rolled.RayThrough(20, 30); // rolled 90 degrees: what was right of centre is now below it
        Assert.Equal(a.Alpha, b.Alpha, 1e-9);
        Assert.Equal(a.Beta, b.Beta, 1e-9);
    }

    [Fact]
    public void ApertureGivesTheTwentyFifteenFraming()
    {
        var scene = new SceneDescription { FieldOfView = null, ViewDistance = 40, CameraAperture = 2 };
        Assert.Equal(0.02 * 40 / 2, scene.HalfFieldOfView, 1e-15);
    }
}
