using System;
using System.Collections.Generic;
using System.Linq;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class RayBatchTests
{
    private static List<string> Lines(int n)
    {
        var lines = new List<string>();
        for (int i = 0; i < n; i++)
        {
            double alpha = -12 + (24.0 * i / n);
            lines.Add(FormattableString.Invariant($"{{\"id\":{i},\"spin\":0.9,\"distance\":1000,\"inclination\":80,\"alpha\":{alpha:R},\"beta\":{(i % 7) - 3},\"discOuter\":20}}"));
        }

        return lines;
    }

    [Fact]
    public void OutputIsInInputOrderAndIdenticalForAnyThreadCount()
    {
        List<string> lines = Lines(5000);
        lines.Insert(17, "{\"id\":\"bad\",\"spin\":2}");
        lines.Insert(40, "   ");
        var one = new List<string>();
        var two = new List<string>();
        var problems = new List<BatchProblem>();
        BatchSummary s1 = RayBatch.Run(lines, TraceSettings.Default, 1, one.Add, problems.Add);
        BatchSummary s2 = RayBatch.Run(lines, TraceSettings.Default, 2, two.Add, _ => { });
        Assert.Equal(one, two);
        Assert.Equal(5001, one.Count);
        Assert.Equal(new BatchSummary(5000, 1, 0), s1);
        Assert.Equal(s1, s2);
        Assert.Contains("\"id\":\"bad\",\"outcome\":\"error\"", one[17]);
        Assert.Equal(18, Assert.Single(problems).LineNumber);
        Assert.StartsWith("{\"id\":0,", one[0]);
        Assert.StartsWith("{\"id\":4999,", one[^1]);
    }

    [Fact]
    public void RunsOfOneSceneTracedInPacketsGiveTheSameLinesAsOneRayAtATime()
    {
        // Scenes change every few lines (spin, a line's own tolerance, a disc), with bad lines between: the runs of
        // one scene, traced together, give every line's bits.
        var lines = new List<string>();
        for (int i = 0; i < 700; i++)
        {
            double spin = (i / 37) % 2 == 0 ? 0.9 : -0.5;
            string tolerance = (i / 53) % 3 == 0 ? ",\"tolerance\":1e-6" : string.Empty;
            string disc = (i / 91) % 2 == 0 ? ",\"discOuter\":20" : string.Empty;
            lines.Add(i % 101 == 50
                ? "{\"id\":\"bad\",\"spin\":1.5}"
                : FormattableString.Invariant($"{{\"id\":{i},\"spin\":{spin:R},\"distance\":40,\"inclination\":85,\"alpha\":{-9 + (18.0 * (i % 97) / 97):R},\"beta\":{(i % 5) - 2}{disc}{tolerance}}}"));
        }

        var scalar = new List<string>();
        var packed = new List<string>();
        BatchSummary one = RayBatch.Run(lines, TraceSettings.Default with { Packets = PacketWidth.None }, 2, scalar.Add, _ => { });
        BatchSummary many = RayBatch.Run(lines, TraceSettings.Default with { Packets = PacketWidth.Four256 }, 2, packed.Add, _ => { });

        Assert.Equal(one, many);
        Assert.Equal(7, one.Errors);
        Assert.Equal(scalar, packed);
    }

    [Fact]
    public void TracingAllocatesNothingPerRay()
    {
        RayRequest[] requests = Enumerable.Range(0, 200)
            .Select(i => new RayRequest(0.9, 1000, 80, -12 + (0.12 * i), 3 - (0.03 * i), 0, 20))
            .ToArray();
        foreach (RayRequest request in requests)
        {
            RayTracer.Trace(request, TraceSettings.Default);
        }

        long before = GC.GetAllocatedBytesForCurrentThread();
        long evaluations = 0;
        foreach (RayRequest request in requests)
        {
            evaluations += RayTracer.Trace(request, TraceSettings.Default).RhsEvaluations;
        }

        long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
        Assert.True(evaluations > 200 * 100);
        Assert.Equal(0, allocated);
    }
}
