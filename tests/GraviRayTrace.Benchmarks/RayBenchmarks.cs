using System.Threading.Tasks;
using BenchmarkDotNet.Attributes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>Single rays of each kind, at three tolerances.</summary>
[MemoryDiagnoser]
public class RayBenchmarks
{
    [Params(1e-8, 1e-9, 1e-10)]
    public double Tolerance { get; set; }

    private TraceSettings Settings => TraceSettings.Default with { Tolerance = Tolerance };

    [Benchmark]
    public RayResult GenericRay() => RayTracer.Trace(Scenes.Generic, Settings);

    [Benchmark]
    public RayResult NearCriticalRay() => RayTracer.Trace(Scenes.NearCritical, Settings);

    [Benchmark]
    public RayResult PolarRay() => RayTracer.Trace(Scenes.Polar, Settings);
}

/// <summary>
/// The throughput figure: 10,000 rays (100 x 100 over +-12 M, spin 0.9, r0 = 1000, inclination 80,
/// disc 0..20) on all cores. Rays per second = 10,000 / mean time.
/// </summary>
[MemoryDiagnoser]
public class BatchBenchmarks
{
    private readonly RayRequest[] _batch = Scenes.Batch();
    private readonly RayResult[] _results = new RayResult[10_000];

    [Params(1e-8, 1e-9, 1e-10)]
    public double Tolerance { get; set; }

    [Benchmark]
    public void TenThousandRaysAllCores()
    {
        TraceSettings settings = TraceSettings.Default with { Tolerance = Tolerance };
        Parallel.For(0, _batch.Length, i => _results[i] = RayTracer.Trace(_batch[i], settings));
    }

    [Benchmark]
    public void TenThousandRaysOneCore()
    {
        TraceSettings settings = TraceSettings.Default with { Tolerance = Tolerance };
        for (int i = 0; i < _batch.Length; i++)
        {
            _results[i] = RayTracer.Trace(_batch[i], settings);
        }
    }
}
