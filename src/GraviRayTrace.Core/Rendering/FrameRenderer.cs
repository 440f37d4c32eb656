using System;
using System.Collections.Concurrent;
using System.Collections.Generic;
using System.Diagnostics;
using System.Linq;
using System.Threading;
using System.Threading.Tasks;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>Image size, quality and threads of a render.</summary>
/// <param name="Width">Pixels across.</param>
/// <param name="Height">Pixels down.</param>
/// <param name="Quality">The quality mode.</param>
/// <param name="Threshold">Largest channel difference of sqrt(linear light), 0..1, that counts as "the same colour".</param>
/// <param name="Threads">Threads to use, 0 for all cores. The image does not depend on it.</param>
/// <param name="MaxSteps">Step budget per ray.</param>
public sealed record RenderSettings(int Width, int Height, QualityMode Quality, double Threshold = RenderSettings.DefaultThreshold, int Threads = 0, int MaxSteps = TraceSettings.DefaultMaxSteps)
{
    /// <summary>The default threshold: about 10 of 255 levels on a perceptual (sqrt of linear) scale.</summary>
    public const double DefaultThreshold = 0.04;

    /// <summary>The most pixels a frame may have.</summary>
    public const long MaxPixels = 100_000_000;

    /// <summary>Checks the settings; returns the first problem with the field's name.</summary>
    /// <returns>Null when valid.</returns>
    public (string Field, string Message)? Validate()
    {
        if (Width < 1 || Height < 1 || (long)Width * Height > MaxPixels)
        {
            return ("size", $"width and height must be >= 1 with at most {MaxPixels} pixels");
        }

        if (!(Threshold >= 0 && Threshold <= 1))
        {
            return ("threshold", "must be in [0, 1]");
        }

        if (MaxSteps < 1)
        {
            return ("max-steps", "must be >= 1");
        }

        return Threads < 0 ? ("threads", "must be >= 0") : null;
    }
}

/// <summary>A pixel whose ray could not be determined (or gave a non-finite colour).</summary>
/// <param name="X">Column.</param>
/// <param name="Y">Row.</param>
/// <param name="Request">The ray, for <c>graviray trace</c>.</param>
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
/// Renders a frame: every pixel's colour is a pure function of its rays, each stage of a quality mode
/// finishes before the next starts, and stages are spread over all cores in tiles handed out dynamically, so the
/// image is bit-identical for any thread count.
/// </summary>
public sealed class FrameRenderer
{
    private const int Block = 4;
    private const int TileRows = 8;
    private const int MaxBadPixelsKept = 10;

    private readonly SceneDescription _scene;
    private readonly RenderSettings _settings;
    private readonly Camera _camera;
    private readonly Shader _shader;
    private readonly TraceSettings _trace;
    private readonly ConcurrentBag<BadPixel> _bad = new();
    private CancellationToken _cancel;
    private long _rays;
    private long _undetermined;

    /// <summary>Prepares a render.</summary>
    /// <param name="scene">The scene (validated).</param>
    /// <param name="settings">Size, quality, threads (validated).</param>
    /// <param name="sky">Sky texture, when the scene shows the sky.</param>
    /// <param name="disc">Disc texture, when the scene shows a textured disc.</param>
    public FrameRenderer(SceneDescription scene, RenderSettings settings, Texture? sky, Texture? disc)
    {
        ArgumentNullException.ThrowIfNull(scene);
        ArgumentNullException.ThrowIfNull(settings);
        _scene = scene;
        _settings = settings;
        _camera = new Camera(scene, settings.Width, settings.Height);
        _shader = new Shader(scene, _camera, sky, disc);
        _trace = TraceSettings.Default with { Tolerance = scene.Tolerance, MaxSteps = settings.MaxSteps };
    }

    /// <summary>Gets the camera (to re-trace single pixels).</summary>
    public Camera Camera => _camera;

    /// <summary>Renders the frame.</summary>
    /// <returns>The frame.</returns>
    public Frame Render() => Render(CancellationToken.None);

    /// <summary>Renders the frame, stopping between tiles when cancelled.</summary>
    /// <param name="cancel">Cancels the render (OperationCanceledException).</param>
    /// <returns>The frame.</returns>
    public Frame Render(CancellationToken cancel)
    {
        _cancel = cancel;
        var watch = Stopwatch.StartNew();
        int w = _settings.Width, h = _settings.Height;
        var pixels = new Rgb[w * h];
        switch (_settings.Quality)
        {
            case QualityMode.UltraHigh:
                ForRows(h, y =>
                {
                    for (int x = 0; x < w; x++)
                    {
                        pixels[(y * w) + x] = Supersample(x, y, 4);
                    }
                });
                break;
            default:
                RenderBlocks(pixels);
                if (_settings.Quality == QualityMode.High)
                {
                    SupersampleEdges(pixels);
                }

                break;
        }

        BadPixel[] bad = _bad.OrderBy(p => p.Y).ThenBy(p => p.X).Take(MaxBadPixelsKept).ToArray();
        var report = new RenderReport(_rays, (double)_rays / (w * (long)h), _undetermined, watch.Elapsed, bad);
        return new Frame(w, h, pixels, report);
    }

    /// <summary>Traces and shades the ray through a point of the image (pixel units).</summary>
    /// <param name="x">Horizontal position.</param>
    /// <param name="y">Vertical position.</param>
    /// <returns>The colour.</returns>
    public Rgb Sample(double x, double y)
    {
        PixelRay ray = _camera.RayThrough(x, y);
        RayResult result = RayTracer.Trace(ray.Request, _trace);
        Interlocked.Increment(ref _rays);
        Rgb colour = _shader.Shade(ray, result);
        if (result.Outcome == RayOutcome.Undetermined || !colour.IsFinite)
        {
            Interlocked.Increment(ref _undetermined);
            _bad.Add(new BadPixel((int)x, (int)y, ray.Request));
            return Rgb.Undetermined;
        }

        return colour;
    }

    private void ForRows(int rows, Action<int> row)
    {
        int tiles = (rows + TileRows - 1) / TileRows;
        var options = new ParallelOptions { MaxDegreeOfParallelism = _settings.Threads > 0 ? _settings.Threads : Environment.ProcessorCount, CancellationToken = _cancel };
        Parallel.For(0, tiles, options, tile =>
        {
            int end = Math.Min(rows, (tile + 1) * TileRows);
            for (int y = tile * TileRows; y < end; y++)
            {
                row(y);
            }
        });
    }

    private Rgb Supersample(int x, int y, int n)
    {
        Rgb sum = Rgb.Black;
        for (int j = 0; j < n; j++)
        {
            for (int i = 0; i < n; i++)
            {
                sum += Sample(x + ((i + 0.5) / n), y + ((j + 0.5) / n));
            }
        }

        return sum * (1.0 / (n * n));
    }

    /// <summary>Low and Medium: one ray per block corner, then per-pixel rays where the corners disagree.</summary>
    private void RenderBlocks(Rgb[] pixels)
    {
        int w = _settings.Width, h = _settings.Height;
        int nx = (w + Block - 1) / Block, ny = (h + Block - 1) / Block;
        var nodes = new Rgb[nx * ny];
        ForRows(ny, j =>
        {
            for (int i = 0; i < nx; i++)
            {
                nodes[(j * nx) + i] = Sample((i * Block) + 0.5, (j * Block) + 0.5);
            }
        });

        bool medium = _settings.Quality != QualityMode.Low;
        double threshold = _settings.Threshold;
        ForRows(ny, bj =>
        {
            for (int bi = 0; bi < nx; bi++)
            {
                Rgb c00 = nodes[(bj * nx) + bi];
                bool interior = bi + 1 < nx && bj + 1 < ny;
                if (!medium)
                {
                    FillBlock(pixels, bi, bj, (_, _) => c00);
                    continue;
                }

                if (interior)
                {
                    Rgb c10 = nodes[(bj * nx) + bi + 1], c01 = nodes[((bj + 1) * nx) + bi], c11 = nodes[((bj + 1) * nx) + bi + 1];
                    double spread = Math.Max(
                        Math.Max(c00.PerceptualDifference(c10), c00.PerceptualDifference(c01)),
                        Math.Max(Math.Max(c00.PerceptualDifference(c11), c10.PerceptualDifference(c01)), Math.Max(c10.PerceptualDifference(c11), c01.PerceptualDifference(c11))));
                    if (spread <= threshold)
                    {
                        FillBlock(pixels, bi, bj, (u, v) => (((c00 * (1 - u)) + (c10 * u)) * (1 - v)) + (((c01 * (1 - u)) + (c11 * u)) * v));
                        continue;
                    }
                }

                // Corners disagree, or the block has no right or lower neighbour: a ray per pixel (its corner is reused).
                for (int dy = 0; dy < Block && (bj * Block) + dy < h; dy++)
                {
                    for (int dx = 0; dx < Block && (bi * Block) + dx < w; dx++)
                    {
                        int x = (bi * Block) + dx, y = (bj * Block) + dy;
                        pixels[(y * w) + x] = dx == 0 && dy == 0 ? c00 : Sample(x + 0.5, y + 0.5);
                    }
                }
            }
        });
    }

    private void FillBlock(Rgb[] pixels, int bi, int bj, Func<double, double, Rgb> colour)
    {
        int w = _settings.Width, h = _settings.Height;
        for (int dy = 0; dy < Block && (bj * Block) + dy < h; dy++)
        {
            for (int dx = 0; dx < Block && (bi * Block) + dx < w; dx++)
            {
                pixels[(((bj * Block) + dy) * w) + (bi * Block) + dx] = colour(dx / (double)Block, dy / (double)Block);
            }
        }
    }

    /// <summary>High: 2 x 2 supersampling of every pixel that differs from its right or lower neighbour.</summary>
    private void SupersampleEdges(Rgb[] pixels)
    {
        int w = _settings.Width, h = _settings.Height;
        double threshold = _settings.Threshold;
        bool[] marked = new bool[w * h];
        for (int y = 0; y < h; y++)
        {
            for (int x = 0; x < w; x++)
            {
                Rgb c = pixels[(y * w) + x];
                if (x + 1 < w && c.PerceptualDifference(pixels[(y * w) + x + 1]) > threshold)
                {
                    marked[(y * w) + x] = marked[(y * w) + x + 1] = true;
                }

                if (y + 1 < h && c.PerceptualDifference(pixels[((y + 1) * w) + x]) > threshold)
                {
                    marked[(y * w) + x] = marked[((y + 1) * w) + x] = true;
                }
            }
        }

        ForRows(h, y =>
        {
            for (int x = 0; x < w; x++)
            {
                if (marked[(y * w) + x])
                {
                    pixels[(y * w) + x] = Supersample(x, y, 2);
                }
            }
        });
    }
}
