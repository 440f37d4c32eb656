using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.Linq;
using GraviRayTrace.Reports;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// <c>dotnet run -c Release --project tests/GraviRayTrace.Benchmarks -- accuracy</c>: error against tolerance
/// for fixed classes of rays, each judged against its own solution at tolerance 1e-14 computed in the same run.
/// Prints a Markdown table (median and maximum over the class).
/// </summary>
public static class AccuracyReport
{
    private const double ReferenceTolerance = 1e-14;

    public static void Run()
    {
        var classes = new (string Name, RayRequest[] Rays)[]
        {
            ("ordinary (grid of the throughput scene)", Scenes.Batch(40)),
            ("1e-3 outside Bardeen's curve", AccuracyBench.NearCritical(1e-3, int.MaxValue)),
            ("1e-5 outside Bardeen's curve", AccuracyBench.NearCritical(1e-5, int.MaxValue)),
            ("1e-7 outside Bardeen's curve", AccuracyBench.NearCritical(1e-7, int.MaxValue)),
            ("polar: inclination 0, 1e-4, 180; alpha = 0", Polar()),
            ("far observers r0 = 1e4, 1e6", Far()),
        };
        double[] tolerances = [1e-6, 1e-8, 1e-9, 1e-10, 1e-12];
        CultureInfo inv = CultureInfo.InvariantCulture;
        Console.WriteLine("| rays | tolerance | direction error, median / max (rad) | disc r error, median / max (relative) | outcome or crossings wrong | steps per ray | RHS per ray |");
        Console.WriteLine("|---|---|---|---|---|---|---|");
        foreach ((string name, RayRequest[] rays) in classes)
        {
            RayResult[] reference = AccuracyBench.TraceAll(rays, ReferenceTolerance);
            foreach (double tolerance in tolerances)
            {
                RayResult[] results = AccuracyBench.TraceAll(rays, tolerance);
                var direction = new List<double>();
                var radius = new List<double>();
                int wrong = 0;
                for (int i = 0; i < rays.Length; i++)
                {
                    if (results[i].Outcome != reference[i].Outcome || results[i].Crossings != reference[i].Crossings)
                    {
                        wrong++;
                        continue;
                    }

                    if (reference[i].Outcome == RayOutcome.Escaped)
                    {
                        direction.Add(AccuracyBench.Angle(results[i], reference[i]));
                    }
                    else if (reference[i].Outcome == RayOutcome.Disc)
                    {
                        radius.Add(Math.Abs(results[i].R - reference[i].R) / reference[i].R);
                    }
                }

                Console.WriteLine(string.Create(inv, $"| {name} ({rays.Length}) | {tolerance:0e0} | {Summary(direction)} | {Summary(radius)} | {wrong} | {results.Average(r => r.Steps):F0} | {results.Average(r => r.RhsEvaluations):F0} |"));
            }
        }

        TimeBatch();
    }

    private static void TimeBatch()
    {
        RayRequest[] batch = Scenes.Batch();
        Console.WriteLine();
        Console.WriteLine("| 10,000-ray batch (spin 0.9, r0 = 1000, inclination 80, disc 0..20, +-12 M) | threads | rays per second (median of 5) |");
        Console.WriteLine("|---|---|---|");
        foreach (double tolerance in new[] { 1e-8, 1e-9, 1e-10 })
        {
            foreach (int threads in new[] { 1, Environment.ProcessorCount })
            {
                var times = new List<double>();
                for (int run = 0; run < 6; run++)
                {
                    var watch = Stopwatch.StartNew();
                    AccuracyBench.TraceAll(batch, tolerance, threads);
                    times.Add(watch.Elapsed.TotalSeconds);
                }

                times.RemoveAt(0); // warm-up
                times.Sort();
                Console.WriteLine(string.Create(CultureInfo.InvariantCulture, $"| tolerance {tolerance:0e0} | {threads} | {batch.Length / times[times.Count / 2]:F0} |"));
            }
        }
    }

    private static string Summary(List<double> errors)
    {
        if (errors.Count == 0)
        {
            return "-";
        }

        errors.Sort();
        return string.Create(CultureInfo.InvariantCulture, $"{errors[errors.Count / 2]:0.0e0} / {errors[^1]:0.0e0}");
    }

    private static RayRequest[] Polar()
    {
        var rays = new List<RayRequest>();
        foreach (double inclination in new[] { 0.0, 1e-4, 180.0 })
        {
            for (int i = 0; i < 40; i++)
            {
                double angle = 2 * Math.PI * i / 40;
                rays.Add(new RayRequest(0.9, 1000, inclination, 9 * Math.Cos(angle), 9 * Math.Sin(angle), 0, 20));
            }
        }

        for (int i = 0; i < 40; i++)
        {
            rays.Add(new RayRequest(0.9, 1000, 80, 0, -20 + i, 0, 20));
        }

        return rays.ToArray();
    }

    private static RayRequest[] Far() =>
        Scenes.Batch(10).Select(r => r with { Distance = 1e4 })
            .Concat(Scenes.Batch(10).Select(r => r with { Distance = 1e6 }))
            .ToArray();
}
