using System.Linq;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class TranslucentDiscTests
{
    [Fact]
    public void ARayPassesThroughTheDiscWhereAnOpaqueDiscStopsIt()
    {
        var opaqueScene = new SceneDescription { ViewInclination = 85, FieldOfView = 40 };
        var translucentScene = opaqueScene with { Effects = opaqueScene.Effects | Effects.Translucent };
        var opaque = new Camera(opaqueScene, 64, 64);
        var translucent = new Camera(translucentScene, 64, 64);
        TraceBounds opaqueBounds = opaque.Bounds(TraceSettings.Default), translucentBounds = translucent.Bounds(TraceSettings.Default);
        Assert.False(opaqueBounds.Translucent);
        Assert.True(translucentBounds.Translucent);

        int throughDisc = 0, twice = 0;
        for (int y = 0; y < 64; y += 2)
        {
            PixelRay ray = opaque.RayThrough(32.5, y + 0.5);
            RayResult stopped = RayTracer.Trace(ray.Start, opaqueBounds, TraceSettings.Default);
            var crossings = default(DiscCrossings);
            RayResult passed = RayTracer.Trace(translucent.RayThrough(32.5, y + 0.5).Start, translucentBounds, TraceSettings.Default, ref crossings);
            if (stopped.Outcome != RayOutcome.Disc)
            {
                // Rays that miss the disc are traced the same either way.
                Assert.Equal(0, crossings.Count);
                Assert.Equal(stopped, passed);
                continue;
            }

            // The first crossing is where the opaque disc stopped the ray, to the bit; then it goes on to the sky
            // or the horizon.
            throughDisc++;
            Assert.True(crossings.Count >= 1);
            Assert.Equal(stopped.R, crossings.R(0));
            Assert.Equal(stopped.Phi, crossings.Phi(0));
            Assert.NotEqual(RayOutcome.Disc, passed.Outcome);
            Assert.NotEqual(RayOutcome.Undetermined, passed.Outcome);
            twice += crossings.Count >= 2 ? 1 : 0;
        }

        Assert.True(throughDisc > 3, $"only {throughDisc} rays of the column hit the disc");
        Assert.True(twice > 0, "no ray of the column crossed the disc twice (the lensed far side behind the near side)");
    }

    [Fact]
    public void ThroughTheDiscTheSkyShowsAndTheImageDiffers()
    {
        var scene = new SceneDescription { ViewInclination = 85, FieldOfView = 40 };
        Texture sky = Texture.FromLinear(4, 2, Enumerable.Repeat(new Rgb(0.5, 0.5, 0.5), 8).ToArray()), disc = TextureGenerators.Disc(64, 16);
        Frame opaque = new FrameRenderer(scene, new RenderSettings(48, 32, QualityMode.Medium), sky, disc).Render();
        Frame translucent = new FrameRenderer(scene with { Effects = scene.Effects | Effects.Translucent }, new RenderSettings(48, 32, QualityMode.Medium), sky, disc).Render();
        Assert.Equal(0, translucent.Report.Undetermined);
        int differ = 0;
        double opaqueLight = 0, translucentLight = 0;
        for (int i = 0; i < opaque.Pixels.Length; i++)
        {
            differ += opaque.Pixels[i] == translucent.Pixels[i] ? 0 : 1;
            opaqueLight += opaque.Pixels[i].R + opaque.Pixels[i].G + opaque.Pixels[i].B;
            translucentLight += translucent.Pixels[i].R + translucent.Pixels[i].G + translucent.Pixels[i].B;
        }

        // What lies behind the disc is added to it (c + (1 - L) * behind), never taken away.
        Assert.True(differ > 20, $"{differ} pixels differ");
        Assert.True(translucentLight > opaqueLight);
    }
}
