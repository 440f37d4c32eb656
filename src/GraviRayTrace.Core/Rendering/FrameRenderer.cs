using System;
using System.Buffers;
using System.Collections.Concurrent;
using System.Collections.Generic;
using System.Diagnostics;
using System.Linq;
using System.Threading;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>Image size, quality and threads of a render (checked by <see cref="Parameters.Validate(ParameterValues)"/>).</summary>
/// <param name="Width">Pixels across.</param>
/// <param name="Height">Pixels down.</param>
/// <param name="Quality">The quality mode.</param>
/// <param name="Threshold">Largest channel difference of sqrt(linear light), 0..1, that counts as "the same colour".</param>
/// <param name="Threads">Threads to use, 0 for all cores. The image does not depend on it.</param>
/// <param name="MaxSteps">Step budget per ray.</param>
/// <param name="Packets">The registers each row's rays are traced in together (<see cref="TraceSettings.Packets"/>: null for the machine's, <see cref="PacketWidth.None"/> for one at a time); the image is the same either way.</param>
public sealed record RenderSettings(int Width, int Height, QualityMode Quality, double Threshold = RenderSettings.DefaultThreshold, int Threads = 0, int MaxSteps = TraceSettings.DefaultMaxSteps, PacketWidth? Packets = null)
{
    /// <summary>The default threshold: about 10 of 255 levels on a perceptual (sqrt of linear) scale.</summary>
    public const double DefaultThreshold = 0.04;

    /// <summary>The default width of a still.</summary>
    public const int DefaultWidth = 640;

    /// <summary>The default height of a still.</summary>
    public const int DefaultHeight = 480;

    /// <summary>The default quality.</summary>
    public const QualityMode DefaultQuality = QualityMode.High;

    /// <summary>The most pixels a frame may have.</summary>
    public const long MaxPixels = 100_000_000;

    /// <summary>
    /// Bytes a render of a frame this size holds at its peak, with headroom: per pixel the linear colour (24 bytes),
    /// High's edge mask (1), the 8-bit image the PNG is encoded from (3), and the block corners (under 1).
    /// </summary>
    public long BytesNeeded => 32L * Width * Height;

    /// <summary>Why a frame this size cannot be rendered with <paramref name="availableBytes"/> of memory, or null.</summary>
    /// <param name="availableBytes">The memory the process may use (GC's TotalAvailableMemoryBytes).</param>
    /// <returns>The problem, or null.</returns>
    public string? MemoryProblem(long availableBytes) => BytesNeeded <= availableBytes / 2 ? null : FormattableString.Invariant(
        $"a {Width} x {Height} frame needs about {BytesNeeded / (1 << 20)} MiB to render, more than half of the {availableBytes / (1 << 20)} MiB this machine lets graviray use");

    /// <summary>The most threads a render may ask for.</summary>
    public const int MaxThreads = 1024;

    /// <summary>The one thread-count rule of every command: 0 means all cores.</summary>
    /// <param name="threads">Threads asked for, 0 to <see cref="MaxThreads"/>.</param>
    /// <returns>Threads to use.</returns>
    public static int ResolveThreads(int threads) => threads > 0 ? threads : Environment.ProcessorCount;

    /// <summary>The one range check of a thread count.</summary>
    /// <param name="threads">Threads asked for.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckThreads(int threads) =>
        threads >= 0 && threads <= MaxThreads ? null : FormattableString.Invariant($"threads must be from 0 (all cores) to {MaxThreads}");
}

/// <summary>A pixel whose ray could not be determined (or gave a non-finite colour).</summary>
/// <param name="X">Column.</param>
/// <param name="Y">Row.</param>
/// <param name="Request">The ray in the <c>trace</c> contract, which re-traces it bit for bit.</param>
public readonly record struct BadPixel(int X, int Y, RayRequest Request);

/// <summary>What a render cost.</summary>
/// <param name="Rays">Rays traced.</param>
/// <param name="RaysPerPixel">Rays per pixel.</param>
/// <param name="Undetermined">Rays that were undetermined or gave a non-finite colour.</param>
/// <param name="Elapsed">Wall time.</param>
/// <param name="BadPixels">The first few such pixels, in reading order.</param>
public sealed record RenderReport(long Rays, double RaysPerPixel, long Undetermined, TimeSpan Elapsed, IReadOnlyList<BadPixel> BadPixels);

/// <summary>A rendered frame in linear light.</summary>
/// <param name="Width">Width.</param>
/// <param name="Height">Height.</param>
/// <param name="Pixels">Row-major colours.</param>
/// <param name="Report">What it cost.</param>
public sealed record Frame(int Width, int Height, Rgb[] Pixels, RenderReport Report);

/// <summary>
/// Renders a frame: every pixel's colour is a pure function of its rays, and each stage of a quality mode reads only
/// rows of the stage before that are finished, rows handed out to all cores as they become ready
/// (<see cref="RowPipeline"/>), so the image is bit-identical for any thread count.
/// </summary>
/// <remarks>
/// A renderer holds only what a frame's rays share (camera, shader, trace bounds, made once); everything one
/// render counts lives in a <see cref="Pass"/> made by that render, so rendering twice reports the same counts
/// twice. Each stage is a <c>readonly struct</c> row operation (as ImageSharp's ParallelRowIterator has), boxed once
/// a stage: no closure per row, block or pixel.
/// </remarks>
public sealed class FrameRenderer
{
    private const int Block = 4;
    private const int MaxBadPixelsKept = 10;

    private readonly RenderSettings _settings;
    private readonly Camera _camera;
    private readonly Shader _shader;
    private readonly TraceSettings _trace;
    private readonly TraceBounds _bounds;

    /// <summary>Prepares a render.</summary>
    /// <param name="scene">The scene (validated).</param>
    /// <param name="settings">Size, quality, threads (validated).</param>
    /// <param name="sky">Sky texture, when the scene shows the sky.</param>
    /// <param name="disc">Disc texture, when the scene shows a textured disc.</param>
    public FrameRenderer(SceneDescription scene, RenderSettings settings, Texture? sky, Texture? disc)
    {
        ArgumentNullException.ThrowIfNull(scene);
        ArgumentNullException.ThrowIfNull(settings);
        _settings = settings;
        _camera = new Camera(scene, settings.Width, settings.Height);
        _shader = new Shader(scene, _camera, sky, disc);
        _trace = _camera.Settings with { MaxSteps = settings.MaxSteps, Packets = settings.Packets };
        _bounds = _camera.Bounds(_trace);
    }

    /// <summary>Gets the camera (to re-trace single pixels).</summary>
    public Camera Camera => _camera;

    /// <summary>Renders the frame.</summary>
    /// <returns>The frame.</returns>
    public Frame Render() => Render(CancellationToken.None);

    /// <summary>Renders the frame, stopping between tiles when cancelled.</summary>
    /// <param name="cancel">Cancels the render (OperationCanceledException).</param>
    /// <returns>The frame.</returns>
    public Frame Render(CancellationToken cancel) => Render(null, cancel);

    /// <summary>Renders the frame, reporting progress after each tile.</summary>
    /// <param name="progress">
    /// Called from the render threads with the fraction done, 0 to 1 (by tiles, each stage weighted by the rays it
    /// usually traces); must be thread-safe. It does not change the image.
    /// </param>
    /// <param name="cancel">Cancels the render (OperationCanceledException).</param>
    /// <returns>The frame.</returns>
    public Frame Render(Action<double>? progress, CancellationToken cancel)
    {
        var watch = Stopwatch.StartNew();
        int w = _settings.Width, h = _settings.Height;
        var pass = new Pass(this, new Rgb[w * h]);
        RowPipeline pipeline;
        switch (_settings.Quality)
        {
            case QualityMode.UltraHigh:
                pipeline = new RowPipeline(new RowStage(new SupersampleRows(pass, null, 4), h, null, 1));
                break;
            default:
                // Weights: Low traces only the corners; Medium's fill and High's edges trace about as many again each.
                double corners = _settings.Quality == QualityMode.Low ? 1 : _settings.Quality == QualityMode.Medium ? 0.5 : 0.3;
                double fill = _settings.Quality == QualityMode.High ? 0.3 : 1 - corners;
                int nx = (w + Block - 1) / Block, ny = (h + Block - 1) / Block;
                var nodes = new Rgb[nx * ny];

                // A row of blocks reads its own corners and the next row's; a row's marks read the pixels of the rows
                // beside it (so their blocks' fill), and its supersamples overwrite pixels the marks beside it read.
                var cornerStage = new RowStage(new BlockCornerRows(pass, nodes, nx), ny, null, corners);
                var fillStage = new RowStage(new BlockFillRows(pass, nodes, nx, ny, _settings.Quality != QualityMode.Low), ny, bj => Math.Min(bj + 1, ny - 1), fill);
                if (_settings.Quality == QualityMode.High)
                {
                    bool[] marked = new bool[w * h];
                    pipeline = new RowPipeline(
                        cornerStage,
                        fillStage,
                        new RowStage(new EdgeRows(pass.Pixels, marked, w, h, _settings.Threshold), h, y => Math.Min((y + 1) / Block, ny - 1), 0),
                        new RowStage(new SupersampleRows(pass, marked, 2), h, y => Math.Min(y + 1, h - 1), 1 - corners - fill));
                }
                else
                {
                    pipeline = new RowPipeline(cornerStage, fillStage);
                }

                break;
        }

        pipeline.Run(RenderSettings.ResolveThreads(_settings.Threads), progress, cancel);
        BadPixel[] bad = pass.Bad.OrderBy(p => p.Y).ThenBy(p => p.X).Take(MaxBadPixelsKept).ToArray();
        var report = new RenderReport(pass.Rays, (double)pass.Rays / (w * (long)h), pass.Undetermined, watch.Elapsed, bad);
        return new Frame(w, h, pass.Pixels, report);
    }

    /// <summary>Traces and shades the ray through a point of the image (pixel units), outside any render.</summary>
    /// <param name="x">Horizontal position.</param>
    /// <param name="y">Vertical position.</param>
    /// <returns>The colour.</returns>
    public Rgb Sample(double x, double y)
    {
        long rays = 0;
        return new Pass(this, []).Sample(x, y, ref rays);
    }

    /// <summary>
    /// High's marks: every pixel that differs from a neighbour to its left, right, top or bottom by more than the
    /// threshold gets 2 x 2 supersampling (both pixels of such a pair are marked). Each row writes only its own marks,
    /// from reads of the finished Medium image, so rows run in parallel and the marks do not depend on the threads.
    /// </summary>
    /// <remarks>
    /// The roots <see cref="Rgb.PerceptualDifference"/> takes are taken for the row and its two neighbours
    /// (<see cref="Rgb.Roots(ReadOnlySpan{Rgb}, Span{Rgb})"/>, the same bits, in vectors), not twice in each of the four
    /// comparisons: 9 square roots a pixel instead of 24, which were about 2 % of a frame's profile.
    /// </remarks>
    private readonly struct EdgeRows(Rgb[] pixels, bool[] marked, int w, int h, double threshold) : IRowOperation
    {
        public void Invoke(int y)
        {
            Rgb[] roots = ArrayPool<Rgb>.Shared.Rent(3 * w);
            int first = Math.Max(0, y - 1), last = Math.Min(h - 1, y + 1);
            int count = (last - first + 1) * w;
            Rgb.Roots(pixels.AsSpan(first * w, count), roots.AsSpan(0, count));

            // The row's roots and its neighbours', where they exist.
            int at = (y - first) * w, above = at - w, below = at + w;
            int row = y * w;
            for (int x = 0; x < w; x++)
            {
                Rgb c = roots[at + x];
                marked[row + x] =
                    (x + 1 < w && c.MaxDifference(roots[at + x + 1]) > threshold)
                    || (x > 0 && roots[at + x - 1].MaxDifference(c) > threshold)
                    || (y + 1 < h && c.MaxDifference(roots[below + x]) > threshold)
                    || (y > 0 && roots[above + x].MaxDifference(c) > threshold);
            }

            ArrayPool<Rgb>.Shared.Return(roots);
        }
    }

    /// <summary>
    /// What one render counts, and its image: made per render, so renders never share counts. Rays are counted in a
    /// local per row and added once per row, so the threads do not contend for one counter on every ray.
    /// </summary>
    private sealed class Pass(FrameRenderer renderer, Rgb[] pixels)
    {
        private long _rays;
        private long _undetermined;

        public Rgb[] Pixels { get; } = pixels;

        public ConcurrentBag<BadPixel> Bad { get; } = new();

        public int Width => renderer._settings.Width;

        public int Height => renderer._settings.Height;

        public double Threshold => renderer._settings.Threshold;

        public long Rays => Interlocked.Read(ref _rays);

        public long Undetermined => Interlocked.Read(ref _undetermined);

        public void AddRays(long rays) => Interlocked.Add(ref _rays, rays);

        /// <summary>
        /// Traces and shades a row's worth of points at once (so the tracer can take them in packets), each exactly as
        /// <see cref="Sample"/> would: the same rays, results and colours, in order.
        /// </summary>
        public void SampleMany(ReadOnlySpan<double> xs, ReadOnlySpan<double> ys, Span<Rgb> colours, ref long rays)
        {
            int n = xs.Length;
            if (renderer._bounds.Translucent || renderer._trace.Packets == PacketWidth.None)
            {
                for (int i = 0; i < n; i++)
                {
                    colours[i] = Sample(xs[i], ys[i], ref rays);
                }

                return;
            }

            PixelRay[] pixelRays = ArrayPool<PixelRay>.Shared.Rent(n);
            RayStart[] starts = ArrayPool<RayStart>.Shared.Rent(n);
            RayResult[] results = ArrayPool<RayResult>.Shared.Rent(n);
            try
            {
                for (int i = 0; i < n; i++)
                {
                    pixelRays[i] = renderer._camera.RayThrough(xs[i], ys[i]);
                    starts[i] = pixelRays[i].Start;
                }

                RayTracer.TraceMany(starts.AsSpan(0, n), renderer._bounds, renderer._trace, results.AsSpan(0, n));
                for (int i = 0; i < n; i++)
                {
                    colours[i] = Shaded(pixelRays[i], results[i], renderer._shader.Shade(pixelRays[i], results[i]), xs[i], ys[i]);
                }

                rays += n;
            }
            finally
            {
                ArrayPool<PixelRay>.Shared.Return(pixelRays);
                ArrayPool<RayStart>.Shared.Return(starts);
                ArrayPool<RayResult>.Shared.Return(results);
            }
        }

        public Rgb Sample(double x, double y, ref long rays)
        {
            PixelRay ray = renderer._camera.RayThrough(x, y);
            RayResult result;
            Rgb colour;
            if (renderer._bounds.Translucent)
            {
                var crossings = default(DiscCrossings);
                result = RayTracer.Trace(ray.Start, renderer._bounds, renderer._trace, ref crossings);
                colour = renderer._shader.Shade(ray, result, crossings);
            }
            else
            {
                result = RayTracer.Trace(ray.Start, renderer._bounds, renderer._trace);
                colour = renderer._shader.Shade(ray, result);
            }

            rays++;
            return Shaded(ray, result, colour, x, y);
        }

        /// <summary>A traced ray's colour, or magenta (counted and kept with its request) when it is undetermined.</summary>
        private Rgb Shaded(in PixelRay ray, in RayResult result, Rgb colour, double x, double y)
        {
            if (result.Outcome == RayOutcome.Undetermined || !colour.IsFinite)
            {
                Interlocked.Increment(ref _undetermined);
                Bad.Add(new BadPixel((int)x, (int)y, renderer._camera.RequestFor(ray)));
                return Rgb.Undetermined;
            }

            return colour;
        }
    }

    /// <summary>UltraHigh (every pixel, n = 4) or High's edges (marked pixels, n = 2): n x n rays per pixel.</summary>
    private readonly struct SupersampleRows(Pass pass, bool[]? marked, int n) : IRowOperation
    {
        public void Invoke(int y)
        {
            int w = pass.Width;
            Rgb[] pixels = pass.Pixels;
            long rays = 0;
            var batch = new RowBatch(w * n * n);
            for (int x = 0; x < w; x++)
            {
                if (marked is null || marked[(y * w) + x])
                {
                    // The sub-pixel points row by row, and the sums below add in that order (an image's bits depend on it).
                    for (int j = 0; j < n; j++)
                    {
                        for (int i = 0; i < n; i++)
                        {
                            batch.Add(x + ((i + 0.5) / n), y + ((j + 0.5) / n), x);
                        }
                    }
                }
            }

            batch.Trace(pass, ref rays);
            for (int k = 0; k < batch.Count; k += n * n)
            {
                Rgb sum = Rgb.Black;
                for (int m = 0; m < n * n; m++)
                {
                    sum += batch.Colour(k + m);
                }

                pixels[(y * w) + batch.Target(k)] = sum * (1.0 / (n * n));
            }

            batch.Return();
            pass.AddRays(rays);
        }
    }

    /// <summary>A row's sample points, traced together; pooled buffers, returned by <see cref="Return"/>.</summary>
    private struct RowBatch
    {
        private readonly double[] _xs;
        private readonly double[] _ys;
        private readonly int[] _targets;
        private readonly Rgb[] _colours;

        public RowBatch(int capacity)
        {
            _xs = ArrayPool<double>.Shared.Rent(Math.Max(1, capacity));
            _ys = ArrayPool<double>.Shared.Rent(Math.Max(1, capacity));
            _targets = ArrayPool<int>.Shared.Rent(Math.Max(1, capacity));
            _colours = ArrayPool<Rgb>.Shared.Rent(Math.Max(1, capacity));
            Count = 0;
        }

        public int Count { get; private set; }

        public void Add(double x, double y, int target)
        {
            int i = Count++;
            _xs[i] = x;
            _ys[i] = y;
            _targets[i] = target;
        }

        public readonly int Target(int i) => _targets[i];

        public readonly Rgb Colour(int i) => _colours[i];

        public readonly void Trace(Pass pass, ref long rays) =>
            pass.SampleMany(_xs.AsSpan(0, Count), _ys.AsSpan(0, Count), _colours.AsSpan(0, Count), ref rays);

        public readonly void Return()
        {
            ArrayPool<double>.Shared.Return(_xs);
            ArrayPool<double>.Shared.Return(_ys);
            ArrayPool<int>.Shared.Return(_targets);
            ArrayPool<Rgb>.Shared.Return(_colours);
        }
    }

    /// <summary>Low and Medium, first stage: one ray per block corner (the block's top-left pixel centre).</summary>
    private readonly struct BlockCornerRows(Pass pass, Rgb[] nodes, int nx) : IRowOperation
    {
        public void Invoke(int j)
        {
            long rays = 0;
            var batch = new RowBatch(nx);
            for (int i = 0; i < nx; i++)
            {
                batch.Add((i * Block) + 0.5, (j * Block) + 0.5, (j * nx) + i);
            }

            batch.Trace(pass, ref rays);
            for (int k = 0; k < batch.Count; k++)
            {
                nodes[batch.Target(k)] = batch.Colour(k);
            }

            batch.Return();
            pass.AddRays(rays);
        }
    }

    /// <summary>
    /// Low and Medium, second stage: Low fills each block with its corner; Medium interpolates where the four corners
    /// agree and traces a ray per pixel where they do not (or where the block has no right or lower neighbour).
    /// </summary>
    private readonly struct BlockFillRows(Pass pass, Rgb[] nodes, int nx, int ny, bool medium) : IRowOperation
    {
        public void Invoke(int bj)
        {
            int w = pass.Width, h = pass.Height;
            Rgb[] pixels = pass.Pixels;
            long rays = 0;
            var batch = new RowBatch(medium ? Block * w : 0);
            for (int bi = 0; bi < nx; bi++)
            {
                Rgb c00 = nodes[(bj * nx) + bi];
                if (!medium)
                {
                    FillFlat(bi, bj, c00);
                    continue;
                }

                if (bi + 1 < nx && bj + 1 < ny)
                {
                    Rgb c10 = nodes[(bj * nx) + bi + 1], c01 = nodes[((bj + 1) * nx) + bi], c11 = nodes[((bj + 1) * nx) + bi + 1];
                    double spread = Math.Max(
                        Math.Max(c00.PerceptualDifference(c10), c00.PerceptualDifference(c01)),
                        Math.Max(Math.Max(c00.PerceptualDifference(c11), c10.PerceptualDifference(c01)), Math.Max(c10.PerceptualDifference(c11), c01.PerceptualDifference(c11))));
                    if (spread <= pass.Threshold)
                    {
                        Fill(bi, bj, c00, c10, c01, c11);
                        continue;
                    }
                }

                // Corners disagree, or the block has no right or lower neighbour: a ray per pixel (its corner is reused),
                // gathered for the whole row of blocks.
                for (int dy = 0; dy < Block && (bj * Block) + dy < h; dy++)
                {
                    for (int dx = 0; dx < Block && (bi * Block) + dx < w; dx++)
                    {
                        int x = (bi * Block) + dx, y = (bj * Block) + dy;
                        if (dx == 0 && dy == 0)
                        {
                            pixels[(y * w) + x] = c00;
                        }
                        else
                        {
                            batch.Add(x + 0.5, y + 0.5, (y * w) + x);
                        }
                    }
                }
            }

            batch.Trace(pass, ref rays);
            for (int k = 0; k < batch.Count; k++)
            {
                pixels[batch.Target(k)] = batch.Colour(k);
            }

            batch.Return();
            pass.AddRays(rays);
        }

        /// <summary>Low: the block in its corner's colour.</summary>
        private void FillFlat(int bi, int bj, Rgb colour)
        {
            int w = pass.Width, h = pass.Height;
            for (int dy = 0; dy < Block && (bj * Block) + dy < h; dy++)
            {
                for (int dx = 0; dx < Block && (bi * Block) + dx < w; dx++)
                {
                    pass.Pixels[(((bj * Block) + dy) * w) + (bi * Block) + dx] = colour;
                }
            }
        }

        /// <summary>Medium: bilinear fill of a block from its four corners.</summary>
        private void Fill(int bi, int bj, Rgb c00, Rgb c10, Rgb c01, Rgb c11)
        {
            int w = pass.Width, h = pass.Height;
            for (int dy = 0; dy < Block && (bj * Block) + dy < h; dy++)
            {
                for (int dx = 0; dx < Block && (bi * Block) + dx < w; dx++)
                {
                    double u = dx / (double)Block, v = dy / (double)Block;
                    pass.Pixels[(((bj * Block) + dy) * w) + (bi * Block) + dx] = (((c00 * (1 - u)) + (c10 * u)) * (1 - v)) + (((c01 * (1 - u)) + (c11 * u)) * v);
                }
            }
        }
    }
}
