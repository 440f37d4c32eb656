using System;
using System.Collections.Generic;
using System.IO;
using System.Text.Json;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

/// <summary>Helpers: trace with checks that every result is well formed.</summary>
internal static class Rays
{
    public static RayResult Trace(double a, double r0, double inclination, double alpha, double beta, double? discInner = null, double? discOuter = null, double tolerance = TraceSettings.DefaultTolerance)
    {
        var request = new RayRequest(a, r0, inclination, alpha, beta, discInner, discOuter);
        TraceSettings settings = TraceSettings.Default with { Tolerance = tolerance };
        Assert.Null(request.Validate(settings));
        RayResult result = RayTracer.Trace(request, settings);
        AssertWellFormed(result);
        return result;
    }

    /// <summary>No NaN passed on, no undetermined ray, and the fields each outcome promises.</summary>
    public static void AssertWellFormed(in RayResult result)
    {
        Assert.NotEqual(RayOutcome.Undetermined, result.Outcome);
        Assert.True(double.IsFinite(result.Drift), "drift must be finite");
        switch (result.Outcome)
        {
            case RayOutcome.Escaped:
                Assert.InRange(result.Theta, 0, Math.PI);
                Assert.True(double.IsFinite(result.Phi));
                break;
            case RayOutcome.Disc:
                Assert.Equal(Math.PI / 2, result.Theta);
                Assert.True(double.IsFinite(result.Phi) && double.IsFinite(result.R));
                break;
            case RayOutcome.Horizon:
                Assert.True(double.IsNaN(result.Theta) && double.IsNaN(result.Phi));
                break;
        }
    }

    public static (double X, double Y, double Z) Direction(double theta, double phi) =>
        (Math.Sin(theta) * Math.Cos(phi), Math.Sin(theta) * Math.Sin(phi), Math.Cos(theta));

    /// <summary>Angle between two asymptotic directions, radians.</summary>
    public static double AngleBetween(double theta1, double phi1, double theta2, double phi2)
    {
        (double x1, double y1, double z1) = Direction(theta1, phi1);
        (double x2, double y2, double z2) = Direction(theta2, phi2);
        double dx = x1 - x2, dy = y1 - y2, dz = z1 - z2;
        return 2 * Math.Asin(Math.Min(1, 0.5 * Math.Sqrt((dx * dx) + (dy * dy) + (dz * dz))));
    }

    public static double AngleBetween(in RayResult a, in RayResult b) => AngleBetween(a.Theta, a.Phi, b.Theta, b.Phi);

    public static IEnumerable<JsonElement> ReadJsonLines(string name)
    {
        foreach (string line in File.ReadLines(Path.Combine(AppContext.BaseDirectory, "Data", name)))
        {
            if (!string.IsNullOrWhiteSpace(line))
            {
                yield return JsonDocument.Parse(line).RootElement.Clone();
            }
        }
    }
}
