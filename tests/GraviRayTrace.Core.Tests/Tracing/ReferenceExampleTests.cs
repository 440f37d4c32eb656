using System;
using System.Collections.Generic;
using System.Linq;
using System.Text.Json;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

/// <summary>
/// The twelve example rays of ../shared/reference (computed independently of this project by a
/// DOP853 integration at 2.3e-14): they pin the conventions (signs of alpha and beta, phi direction,
/// crossing counts, errors). The physics itself is tested against analytic results elsewhere.
/// </summary>
public class ReferenceExampleTests
{
    public static TheoryData<string> Ids => new(Rays.ReadJsonLines("example-rays.jsonl").Select(e => e.GetProperty("id").GetString()!));

    [Theory]
    [MemberData(nameof(Ids))]
    public void ExampleRayMatches(string id)
    {
        JsonElement input = Rays.ReadJsonLines("example-rays.jsonl").Single(e => e.GetProperty("id").GetString() == id);
        JsonElement expected = Rays.ReadJsonLines("example-rays.expected.jsonl").Single(e => e.GetProperty("id").GetString() == id);
        RayLine line = RayJson.Parse(input.GetRawText(), TraceSettings.Default);
        string outcome = expected.GetProperty("outcome").GetString()!;
        if (outcome == "error")
        {
            Assert.False(line.IsValid);
            Assert.Equal(expected.GetProperty("message").GetString(), line.Error);
            return;
        }

        Assert.True(line.IsValid, line.Error);
        RayResult result = RayTracer.Trace(line.Request, TraceSettings.Default);
        Rays.AssertWellFormed(result);
        Assert.Equal(outcome, RayJson.OutcomeName(result.Outcome));
        Assert.Equal(expected.GetProperty("crossings").GetInt32(), result.Crossings);
        if (outcome == "escaped")
        {
            double angle = Rays.AngleBetween(result.Theta, result.Phi, expected.GetProperty("theta").GetDouble(), expected.GetProperty("phi").GetDouble());
            Assert.True(angle < 1e-7, $"direction off by {angle} rad");

            // phi is the total unwrapped azimuth, not just its value mod 2 pi.
            Assert.Equal(expected.GetProperty("phi").GetDouble(), result.Phi, 1e-7);
        }
        else if (outcome == "disc")
        {
            double r = expected.GetProperty("r").GetDouble();
            Assert.Equal(r, result.R, 1e-7 * r);
            Assert.Equal(expected.GetProperty("phi").GetDouble(), result.Phi, 1e-6);
        }
    }

    [Fact]
    public void TheDataFilesAreThere()
    {
        // Guards the theory above against silently running on no data.
        List<JsonElement> inputs = Rays.ReadJsonLines("example-rays.jsonl").ToList();
        Assert.Equal(12, inputs.Count);
        Assert.Equal(12, Rays.ReadJsonLines("example-rays.expected.jsonl").Count());
    }
}
