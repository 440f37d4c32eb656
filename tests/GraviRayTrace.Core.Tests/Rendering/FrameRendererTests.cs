using System;
using System.Linq;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class FrameRendererTests
{
    private static readonly Texture s_disc = TextureGenerators.Disc(64, 16);

    /// <summary>A small sky with structure everywhere (so lensing shows), deterministic.</summary>
    private static readonly Texture s_sky = Checkerboard(64, 32);

    internal static Texture Checkerboard(int w, int h)
    {
        var texels = new Rgb[w * h];
        for (int y = 0; y < h; y++)
        {
            for (int x = 0; x < w; x++)
            {
                bool odd = ((x / 4) + (y / 4)) % 2 == 1;
                texels[(y * w) + x] = odd ? new Rgb(0.1, 0.2, 0.6) : new Rgb(0.7, 0.6, 0.2);
            }
        }

        return Texture.FromLinear(w, h, texels);
    }

    internal static Frame Render(SceneDescription scene, int w, int h, QualityMode quality, int threads = 0, int maxSteps = 20_000) =>
        new FrameRenderer(scene, new RenderSettings(w, h, quality, Threads: threads, MaxSteps: maxSteps), s_sky, s_disc).Render();

    private static void AssertMirrored(Frame a, Frame b, double tolerance)
    {
        for (int y = 0; y < a.Height; y++)
        {
            for (int x = 0; x < a.Width; x++)
            {
                Rgb left = a.Pixels[(y * a.Width) + x];
                Rgb right = b.Pixels[(y * b.Width) + (b.Width - 1 - x)];
                Assert.True(left.MaxDifference(right) <= tolerance, $"pixel ({x}, {y}): {left} vs {right}");
            }
        }
    }

    [Fact]
    public void AFrameNeedingMoreThanHalfTheMemoryIsRefusedBeforeItIsRendered()
    {
        var largest = new RenderSettings(10_000, 10_000, QualityMode.High); // RenderSettings.MaxPixels
        Assert.Equal(3_200_000_000, largest.BytesNeeded);
        Assert.Null(largest.MemoryProblem(8L << 30));
        Assert.Contains("10000 x 10000 frame needs about 3051 MiB", largest.MemoryProblem(4L << 30));
    }

    [Theory]
    [InlineData(QualityMode.Low, GraviRayTrace.Tracing.PacketWidth.Two512)]
    [InlineData(QualityMode.Medium, GraviRayTrace.Tracing.PacketWidth.Four256)]
    [InlineData(QualityMode.High, GraviRayTrace.Tracing.PacketWidth.Two512)]
    [InlineData(QualityMode.High, GraviRayTrace.Tracing.PacketWidth.Four256)]
    [InlineData(QualityMode.High, GraviRayTrace.Tracing.PacketWidth.Eight128)]
    [InlineData(QualityMode.UltraHigh, GraviRayTrace.Tracing.PacketWidth.Four256)]
    public void RaysTracedInPacketsGiveTheSameImageBitForBit(QualityMode quality, GraviRayTrace.Tracing.PacketWidth width)
    {
        // A frame of the 2015 path with the shadow's edge, the disc and the sky, one ray at a time and in packets
        // (forced to a width, in software where the machine lacks it), and with the report's counts.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription { Effects = Effects.Sky | Effects.Disc | Effects.Redshift }, 5000, 25);
        var settings = new RenderSettings(48, 36, quality, Threads: 2);
        Frame scalar = new FrameRenderer(scene, settings with { Packets = GraviRayTrace.Tracing.PacketWidth.None }, s_sky, s_disc).Render();
        Frame packed = new FrameRenderer(scene, settings with { Packets = width }, s_sky, s_disc).Render();

        Assert.Equal(scalar.Report.Rays, packed.Report.Rays);
        Assert.Equal(scalar.Report.Undetermined, packed.Report.Undetermined);
        for (int i = 0; i < scalar.Pixels.Length; i++)
        {
            Assert.True(scalar.Pixels[i] == packed.Pixels[i], $"pixel {i}: {scalar.Pixels[i]} one at a time, {packed.Pixels[i]} in packets");
        }
    }

    [Theory]
    [InlineData(QualityMode.Low)]
    [InlineData(QualityMode.High)]
    [InlineData(QualityMode.UltraHigh)]
    public void ProgressRisesToOneAndChangesNothing(QualityMode quality)
    {
        var scene = new SceneDescription();
        var settings = new RenderSettings(40, 30, quality, Threads: 2);
        var seen = new System.Collections.Concurrent.ConcurrentBag<double>();
        Frame plain = new FrameRenderer(scene, settings, s_sky, s_disc).Render();
        Frame reported = new FrameRenderer(scene, settings, s_sky, s_disc).Render(seen.Add, System.Threading.CancellationToken.None);
        Assert.Equal(plain.Pixels, reported.Pixels);
        Assert.NotEmpty(seen);
        Assert.All(seen, f => Assert.InRange(f, 0, 1));
        Assert.Equal(1, seen.Max(), 12);
    }

    [Fact]
    public void ANonRotatingHoleGivesAMirrorSymmetricImage()
    {
        // a = 0 with a disc whose colour depends on r only: left and right are mirror images.
        // UltraHigh's 4 x 4 sub-pixel grid is itself mirror-symmetric (Medium's blocks are anchored at the left edge).
        var scene = new SceneDescription { Spin = 0, Effects = Effects.Disc | Effects.Blackbody };
        Frame frame = Render(scene, 40, 30, QualityMode.UltraHigh);
        AssertMirrored(frame, frame, 1e-9);
        Assert.Contains(frame.Pixels, p => p.R > 0.05);
    }

    [Fact]
    public void ReversingTheSpinMirrorsTheImage()
    {
        // (a, phi) -> (-a, -phi) is a symmetry; with redshift and beaming the Doppler-bright side swaps too.
        var scene = new SceneDescription { Spin = 0.9, Effects = Effects.Disc | Effects.Blackbody | Effects.Redshift | Effects.Beaming };
        Frame plus = Render(scene, 40, 30, QualityMode.UltraHigh);
        Frame minus = Render(scene with { Spin = -0.9 }, 40, 30, QualityMode.UltraHigh);
        AssertMirrored(plus, minus, 1e-9);

        // And the image is not symmetric by itself: the approaching side (left, for a > 0 seen with north up) is brighter.
        double left = 0, right = 0;
        for (int y = 0; y < 30; y++)
        {
            for (int x = 0; x < 20; x++)
            {
                left += plus.Pixels[(y * 40) + x].G;
                right += plus.Pixels[(y * 40) + 39 - x].G;
            }
        }

        Assert.True(left > 1.5 * right, $"left {left}, right {right}");
    }

    [Fact]
    public void WithoutTheDiscOnlyTheShadowAndTheLensedSkyRemain()
    {
        var withDisc = new SceneDescription { Effects = Effects.Sky | Effects.Disc };
        var skyOnly = withDisc with { Effects = Effects.Sky };
        Frame a = Render(withDisc, 40, 30, QualityMode.Low);
        Frame b = Render(skyOnly, 40, 30, QualityMode.Low);

        // Every pixel of the sky-only image is sky or shadow; the disc image differs exactly where a disc was hit.
        Assert.All(b.Pixels, p => Assert.True(p.MaxDifference(Rgb.Black) < 1e-12 || p.B > 0.01));
        Assert.True(Enumerable.Range(0, a.Pixels.Length).Count(i => a.Pixels[i] != b.Pixels[i]) > 100);
        Assert.Contains(b.Pixels, p => p == Rgb.Black);
    }

    [Fact]
    public void TheImageIsIdenticalForAnyThreadCount()
    {
        var scene = new SceneDescription { Effects = Effects.Sky | Effects.Disc | Effects.Redshift | Effects.Beaming };
        Frame one = Render(scene, 36, 28, QualityMode.High, threads: 1);
        Frame two = Render(scene, 36, 28, QualityMode.High, threads: 2);
        Frame seven = Render(scene, 36, 28, QualityMode.High, threads: 7);
        Assert.Equal(one.Pixels, two.Pixels);
        Assert.Equal(one.Pixels, seven.Pixels);
        Assert.Equal(one.Report.Rays, two.Report.Rays);
        Assert.Equal(one.Report.Rays, seven.Report.Rays);
    }

    [Fact]
    public void QualityModesSpendTheRaysTheyPromise()
    {
        var scene = new SceneDescription();
        int w = 42, h = 30;
        int nodes = ((w + 3) / 4) * ((h + 3) / 4);
        Frame low = Render(scene, w, h, QualityMode.Low);
        Frame medium = Render(scene, w, h, QualityMode.Medium);
        Frame high = Render(scene, w, h, QualityMode.High);
        Frame ultra = Render(scene, w, h, QualityMode.UltraHigh);
        Assert.Equal(nodes, low.Report.Rays);
        Assert.Equal(16L * w * h, ultra.Report.Rays);
        Assert.InRange(medium.Report.Rays, nodes + 1, (long)w * h);
        Assert.True(high.Report.Rays > medium.Report.Rays);

        // Low fills each 4 x 4 block with its corner's colour.
        Assert.Equal(low.Pixels[0], low.Pixels[(3 * w) + 3]);
    }

    [Fact]
    public void MediumTracesOnlyWhereBlocksDisagree()
    {
        // A black scene (no sky, no disc): every block agrees, so Medium traces the corners plus the last block
        // column and row per pixel, and nothing else.
        var scene = new SceneDescription { Effects = Effects.None };
        int w = 42, h = 30;
        int nx = (w + 3) / 4, ny = (h + 3) / 4;
        int lastColumnWidth = w - (4 * (nx - 1)), lastRowHeight = h - (4 * (ny - 1));
        long perPixel = ((long)lastColumnWidth * h) + ((long)lastRowHeight * w) - ((long)lastColumnWidth * lastRowHeight);
        long cornersReused = nx + ny - 1;
        Frame medium = Render(scene, w, h, QualityMode.Medium);
        Assert.Equal((nx * ny) + perPixel - cornersReused, medium.Report.Rays);

        // High supersamples only pixels that differ from a neighbour: none here.
        Assert.Equal(medium.Report.Rays, Render(scene, w, h, QualityMode.High).Report.Rays);
    }

    [Fact]
    public void HighSupersamplesExactlyThePixelsOnColourEdges()
    {
        // Sky only: High adds 4 rays for each pixel that differs from its right or lower neighbour in the Medium image.
        var scene = new SceneDescription { Effects = Effects.Sky };
        int w = 40, h = 30;
        Frame medium = Render(scene, w, h, QualityMode.Medium);
        Frame high = Render(scene, w, h, QualityMode.High);
        int edges = 0;
        for (int y = 0; y < h; y++)
        {
            for (int x = 0; x < w; x++)
            {
                Rgb c = medium.Pixels[(y * w) + x];
                bool edge = (x + 1 < w && c.PerceptualDifference(medium.Pixels[(y * w) + x + 1]) > RenderSettings.DefaultThreshold)
                    || (y + 1 < h && c.PerceptualDifference(medium.Pixels[((y + 1) * w) + x]) > RenderSettings.DefaultThreshold)
                    || (x > 0 && c.PerceptualDifference(medium.Pixels[(y * w) + x - 1]) > RenderSettings.DefaultThreshold)
                    || (y > 0 && c.PerceptualDifference(medium.Pixels[((y - 1) * w) + x]) > RenderSettings.DefaultThreshold);
                edges += edge ? 1 : 0;
            }
        }

        Assert.True(edges > 50);
        Assert.Equal(medium.Report.Rays + (4L * edges), high.Report.Rays);
    }

    [Fact]
    public void SupersamplesAreDistinctRays()
    {
        // The 2015 program cast sub-pixel offsets to int, so its 16 "samples" were one ray 16 times. Against a white
        // sky every ray is 0 (shadow) or 1: an UltraHigh pixel on the shadow's edge must be k/16 with 0 < k < 16.
        var scene = new SceneDescription { Effects = Effects.Sky };
        var white = Texture.FromLinear(4, 2, Enumerable.Repeat(new Rgb(1, 1, 1), 8).ToArray());
        Frame ultra = new FrameRenderer(scene, new RenderSettings(40, 30, QualityMode.UltraHigh), white, null).Render();
        Frame low = new FrameRenderer(scene, new RenderSettings(40, 30, QualityMode.Low), white, null).Render();
        Assert.All(low.Pixels, p => Assert.True(p.R is 0 or 1));
        Rgb[] blends = ultra.Pixels.Where(p => p.R > 0 && p.R < 1).ToArray();
        Assert.True(blends.Length > 10, $"{blends.Length} edge pixels"); // the shadow is ~8 px across here: ~25 px of edge
        Assert.All(blends, p => Assert.Equal(Math.Round(p.R * 16), p.R * 16, 1e-9));
    }

    [Theory]
    [InlineData(QualityMode.Low)]
    [InlineData(QualityMode.High)]
    [InlineData(QualityMode.UltraHigh)]
    public void RenderingTwiceWithOneRendererReportsTheSameCountsTwice(QualityMode quality)
    {
        // Counts belong to a render, not to the renderer: a second render of the same frame must not add to the first.
        // At the old fixed tolerance: a 12 x 9 frame's own would be loose enough to need fewer steps than the budget.
        var renderer = new FrameRenderer(new SceneDescription { Tolerance = 1e-9 }, new RenderSettings(12, 9, quality, MaxSteps: 40), s_sky, s_disc);
        Frame first = renderer.Render();
        Frame second = renderer.Render();
        Assert.True(first.Report.Rays > 0);
        Assert.True(first.Report.Undetermined > 0, "the small step budget should leave some rays undetermined");
        Assert.Equal(first.Report.Rays, second.Report.Rays);
        Assert.Equal(first.Report.Undetermined, second.Report.Undetermined);
        Assert.Equal(first.Report.BadPixels, second.Report.BadPixels);
        Assert.Equal(first.Pixels, second.Pixels);
    }

    [Fact]
    public void UndeterminedRaysAreMagentaCountedAndReportedWithACommand()
    {
        var scene = new SceneDescription { Tolerance = 1e-9 };
        Frame frame = Render(scene, 8, 8, QualityMode.Low, maxSteps: 3);
        Assert.Equal(frame.Report.Rays, frame.Report.Undetermined);
        Assert.All(frame.Pixels, p => Assert.Equal(Rgb.Undetermined, p));
        BadPixel first = frame.Report.BadPixels[0];
        Assert.Equal((0, 0), (first.X, first.Y));
        Assert.Equal((0.9, 30.0, 80.0), (first.Request.Spin, first.Request.Distance, first.Request.InclinationDegrees));

        // The reported request is the pixel's ray itself: traced again, it ends the same way.
        var settings = GraviRayTrace.Tracing.TraceSettings.Default with { MaxSteps = 3 };
        Assert.Equal(GraviRayTrace.Tracing.RayOutcome.Undetermined, GraviRayTrace.Tracing.RayTracer.Trace(first.Request, settings).Outcome);
    }

    [Fact]
    public void ThePerPixelPathAllocatesNothing()
    {
        // Camera ray, trace and shade: what the renderer does for every pixel (the frame's buffers aside).
        var scene = new SceneDescription { Effects = Effects.Sky | Effects.Disc | Effects.Redshift | Effects.Beaming };
        var camera = new Camera(scene, 64, 48);
        var shader = new Shader(scene, camera, s_sky, s_disc);
        GraviRayTrace.Tracing.TraceBounds bounds = camera.Bounds(GraviRayTrace.Tracing.TraceSettings.Default);
        double Tile()
        {
            double sum = 0;
            for (int y = 0; y < 48; y += 2)
            {
                for (int x = 0; x < 64; x += 2)
                {
                    PixelRay ray = camera.RayThrough(x + 0.5, y + 0.5);
                    sum += shader.Shade(ray, GraviRayTrace.Tracing.RayTracer.Trace(ray.Start, bounds, GraviRayTrace.Tracing.TraceSettings.Default)).R;
                }
            }

            return sum;
        }

        Tile();
        long before = GC.GetAllocatedBytesForCurrentThread();
        double total = Tile();
        Assert.Equal(0, GC.GetAllocatedBytesForCurrentThread() - before);
        Assert.True(total > 0);
    }
}
