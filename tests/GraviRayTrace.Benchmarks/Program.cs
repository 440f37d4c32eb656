using BenchmarkDotNet.Running;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// Entry point. <c>-- --filter '*'</c> runs the BenchmarkDotNet suite (memory diagnoser on: the hot-path
/// benchmarks must report 0 B allocated). Accuracy has one report, <c>graviray bench accuracy</c>; this suite
/// measures time and memory only.
/// </summary>
public static class Program
{
    public static void Main(string[] args)
    {
        BenchmarkSwitcher.FromAssembly(typeof(Program).Assembly).Run(args);
    }
}
