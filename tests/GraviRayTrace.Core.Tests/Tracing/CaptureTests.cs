using System;
using System.Collections.Generic;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class CaptureTests
{
    public static TheoryData<double, double, bool> Scenes => new()
    {
        { 0.0, 80, true },
        { 0.9, 80, true },
        { 0.9, 17, false },
        { -0.9, 163, true },
        { 0.9999, 60, true },
        { 0.5, 90, true },
    };

    [Theory]
    [MemberData(nameof(Scenes))]
    public void ARayEndedWhenCapturedHasTheOutcomeOfTheFullTrace(double a, double inclination, bool disc)
    {
        // Rays across the shadow and round its edge, down to 1e-4 inside and outside Bardeen's critical curve, traced to
        // r+ (1 + margin) and ended at the capture radius once proven to fall in. Every ray not so ended must be the
        // same bits (the capture changes nothing before it), but for the right-hand sides of a capture event flagged
        // in the step that met the disc first; every ended one a horizon in the full trace too, in fewer steps.
        TraceSettings settings = TraceSettings.Default;
        var metric = new KerrMetric(a);
        double inner = metric.IscoPrograde;
        var full = new TraceBounds(metric, settings, disc, inner, 30);
        var early = new TraceBounds(metric, settings, disc, inner, 30, endWhenCaptured: true);
        List<RayStart> starts = Rays(a, inclination);
        var packed = new RayResult[starts.Count];
        RayTracer.TracePackets(starts.ToArray(), early, settings, packed, PacketWidth.Four256);
        int captured = 0, horizons = 0;
        long saved = 0;
        for (int i = 0; i < starts.Count; i++)
        {
            RayStart start = starts[i];
            RayResult whole = RayTracer.Trace(start, full, settings);
            RayResult ended = RayTracer.Trace(start, early, settings);
            Assert.Equal(ended, packed[i]);
            horizons += whole.Outcome == RayOutcome.Horizon ? 1 : 0;
            if (early.HorizonU(start.Constants, start.Distance) == early.UStop || ended.Outcome != RayOutcome.Horizon)
            {
                Assert.True(ended.RhsEvaluations >= whole.RhsEvaluations);
                Assert.Equal(whole with { RhsEvaluations = ended.RhsEvaluations }, ended);
                continue;
            }

            captured++;
            Assert.True(whole.Outcome == RayOutcome.Horizon, $"ray {i} ({start.Constants.Lambda:R}, {start.Constants.Eta:R}): {whole} in full");
            Assert.True(ended.RhsEvaluations < whole.RhsEvaluations, $"ray {i}: {ended.RhsEvaluations} right-hand sides ended early, {whole.RhsEvaluations} in full");
            saved += whole.RhsEvaluations - ended.RhsEvaluations;
        }

        Assert.True(captured >= 3 && captured * 10 >= horizons * 9, $"only {captured} rays of {horizons} horizons were ended early");
        Assert.True(saved > 0);
    }

    [Fact]
    public void ACameraInsideTheCaptureRadiusTracesAsBefore()
    {
        // The proof needs the ray to pass the capture radius inward; from inside it nothing is ended early.
        TraceSettings settings = TraceSettings.Default;
        var metric = new KerrMetric(0.9);
        var early = new TraceBounds(metric, settings, true, 8, 30, endWhenCaptured: true);
        PhotonConstants constants = new RayRequest(0.9, 6, 80, 0.5, 0.5).Start().Constants;
        Assert.Equal(early.UStop, early.HorizonU(constants, 6));
        Assert.NotEqual(early.UStop, early.HorizonU(constants, 9));
    }

    private static List<RayStart> Rays(double a, double inclination)
    {
        var starts = new List<RayStart>();
        var observer = new ObserverPosition(a, 1000, inclination);
        for (int j = 0; j < 9; j++)
        {
            for (int i = 0; i < 9; i++)
            {
                starts.Add(observer.Launch(-8 + (2 * i), -8 + (2 * j)));
            }
        }

        // Round the critical curve, 1e-4 inside and outside it.
        double sin = Math.Sin(inclination * Math.PI / 180), cos = Math.Cos(inclination * Math.PI / 180);
        double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
        for (int i = 0; i <= 20; i++)
        {
            // Schwarzschild's curve is the circle b = 3 sqrt 3, lambda = b sin(psi), eta = b^2 cos^2(psi) (sin theta0 = 1).
            // Psi stays off the multiples of pi, where lambda would be a rounding error of 0: such a ray turns 1e-16 rad
            // from the pole, a hard case of its own.
            double psi = Math.PI * (i + 0.5) / 21;
            (double lambda, double eta) = a == 0
                ? (Math.Sqrt(27) * Math.Sin(psi), 27 * Math.Cos(psi) * Math.Cos(psi))
                : Kerr.CriticalConstants(a, rMin + ((rMax - rMin) * i / 20));
            double beta2 = eta + (a * a * cos * cos) - (lambda * lambda * cos * cos / (sin * sin));
            if (!(beta2 > 0))
            {
                continue;
            }

            foreach (double scale in new[] { 1 - 1e-4, 1 + 1e-4 })
            {
                starts.Add(observer.Launch(scale * -lambda / sin, scale * Math.Sqrt(beta2)));
                starts.Add(observer.Launch(scale * -lambda / sin, -scale * Math.Sqrt(beta2)));
            }
        }

        return starts;
    }
}
