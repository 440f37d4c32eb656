using BenchmarkDotNet.Attributes;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// One 64 x 64 tile of the default scene, a ray per pixel: camera, trace and shade, the renderer's per-pixel hot
/// path without the frame's buffers. Allocates nothing.
/// </summary>
[MemoryDiagnoser]
public class TileBenchmarks
{
    private Camera _camera = null!;
    private Shader _shader = null!;
    private TraceBounds _bounds;

    [GlobalSetup]
    public void Setup()
    {
        (Texture sky, Texture disc) = Textures.Load();
        var scene = new SceneDescription { Tolerance = TraceSettings.DefaultTolerance };
        _camera = new Camera(scene, 640, 480);
        _shader = new Shader(scene, _camera, sky, disc);
        _bounds = _camera.Bounds(TraceSettings.Default);
    }

    /// <summary>The tile next to the shadow (pixels 256..319 x 160..223): lensed disc, sky and shadow edge.</summary>
    [Benchmark]
    public double Tile64()
    {
        double sum = 0;
        for (int y = 160; y < 224; y++)
        {
            for (int x = 256; x < 320; x++)
            {
                PixelRay ray = _camera.RayThrough(x + 0.5, y + 0.5);
                RayResult result = RayTracer.Trace(ray.Start, _bounds, TraceSettings.Default);
                sum += _shader.Shade(ray, result).G;
            }
        }

        return sum;
    }
}
