using BenchmarkDotNet.Attributes;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// Packets against one ray at a time, on one core: the pixel-centre rays of a 64 x 48 grid over a frame of the 2015
/// path (frame 4648, r = 130, 1600 x 1200), at that frame's picture tolerance and at 1e-9. Rays per second per core
/// = 3,072 / mean time. Both packet widths run, whatever this machine would choose.
/// </summary>
[MemoryDiagnoser]
public class PacketBenchmarks
{
    private RayStart[] _starts = [];
    private RayResult[] _results = [];
    private TraceBounds _bounds;
    private TraceSettings _settings;

    [Params("picture", "1e-9")]
    public string Tolerance { get; set; } = "picture";

    [GlobalSetup]
    public void Setup()
    {
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 4648, 25);
        var camera = new Camera(scene, 1600, 1200);
        _settings = Tolerance == "picture" ? camera.Settings : TraceSettings.Default with { Tolerance = 1e-9 };
        _bounds = camera.Bounds(_settings);
        _starts = new RayStart[64 * 48];
        for (int j = 0; j < 48; j++)
        {
            for (int i = 0; i < 64; i++)
            {
                _starts[(j * 64) + i] = camera.RayThrough((i * 25) + 12.5, (j * 25) + 12.5).Start;
            }
        }

        _results = new RayResult[_starts.Length];
    }

    [Benchmark(Baseline = true)]
    public void Scalar() => RayTracer.TraceMany(_starts, _bounds, _settings with { Packets = PacketWidth.None }, _results);

    /// <summary>Sixteen lanes in two AVX-512 registers (in software where the processor has no AVX-512).</summary>
    [Benchmark]
    public void Packets512() => RayTracer.TracePackets(_starts, _bounds, _settings, _results, PacketWidth.Two512);

    /// <summary>Sixteen lanes in four 256-bit registers (AVX2).</summary>
    [Benchmark]
    public void Packets256() => RayTracer.TracePackets(_starts, _bounds, _settings, _results, PacketWidth.Four256);
}
