using BenchmarkDotNet.Running;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// Entry point. <c>-- --filter '*'</c> runs the BenchmarkDotNet suite (memory diagnoser on: the hot-path
/// benchmarks must report 0 B allocated); <c>-- accuracy</c> prints the accuracy and throughput report.
/// </summary>
public static class Program
{
    public static void Main(string[] args)
    {
        if (args.Length == 1 && args[0] == "accuracy")
        {
            AccuracyReport.Run();
            return;
        }

        BenchmarkSwitcher.FromAssembly(typeof(Program).Assembly).Run(args);
    }
}
