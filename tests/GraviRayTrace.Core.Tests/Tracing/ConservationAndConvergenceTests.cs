using System;
using System.Collections.Generic;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class ConservationAndConvergenceTests
{
    /// <summary>A fixed, seeded spread of ordinary rays over spins, inclinations and the image plane.</summary>
    public static IEnumerable<(double A, double Inc, double Alpha, double Beta)> OrdinaryRays()
    {
        var random = new Random(42);
        for (int i = 0; i < 60; i++)
        {
            double a = (random.NextDouble() * 1.9) - 0.95;
            double inc = 5 + (random.NextDouble() * 170);
            double alpha = (random.NextDouble() - 0.5) * 30;
            double beta = (random.NextDouble() - 0.5) * 30;
            yield return (a, inc, alpha, beta);
        }
    }

    [Fact]
    public void FirstIntegralsStayWithinAFewHundredTolerances()
    {
        // p_u^2 = U(u) and p_theta^2 = Theta(theta) hold exactly on a photon path (together: the null condition
        // with Carter's constant); no step may stray from them by more than its tolerance, scaled by their size.
        foreach (double tolerance in new[] { 1e-6, 1e-9, 1e-12 })
        {
            foreach ((double a, double inc, double alpha, double beta) in OrdinaryRays())
            {
                RayResult result = Rays.Trace(a, 1000, inc, alpha, beta, tolerance: tolerance);
                double scale = 1 + (alpha * alpha) + (beta * beta);
                Assert.True(result.Drift < 300 * tolerance * scale, $"drift {result.Drift} at tol {tolerance}");
                Assert.True(result.Drift > 0, "a drift of exactly 0 means nothing was measured");
            }
        }
    }

    [Fact]
    public void DriftFallsAsTheToleranceTightens()
    {
        double loose = 0, tight = 0;
        foreach ((double a, double inc, double alpha, double beta) in OrdinaryRays())
        {
            loose += Rays.Trace(a, 1000, inc, alpha, beta, tolerance: 1e-6).Drift;
            tight += Rays.Trace(a, 1000, inc, alpha, beta, tolerance: 1e-10).Drift;
        }

        Assert.True(tight < loose * 1e-3, $"drift {loose} at 1e-6 vs {tight} at 1e-10");
    }

    [Fact]
    public void ErrorIsProportionalToTheTolerance()
    {
        // The method's adaptive order: error per step ~ tol with local extrapolation, so global error ~ tol^1.
        // Judged against each ray's own solution at 1e-13, four decades tighter than the tightest setting.
        double[] tolerances = [1e-5, 1e-7, 1e-9];
        double[] meanError = new double[tolerances.Length];
        int count = 0;
        foreach ((double a, double inc, double alpha, double beta) in OrdinaryRays())
        {
            RayResult reference = Rays.Trace(a, 1000, inc, alpha, beta, discInner: 0, discOuter: 30, tolerance: 1e-13);
            for (int i = 0; i < tolerances.Length; i++)
            {
                RayResult result = Rays.Trace(a, 1000, inc, alpha, beta, discInner: 0, discOuter: 30, tolerance: tolerances[i]);
                Assert.Equal(reference.Outcome, result.Outcome);
                double error = reference.Outcome switch
                {
                    RayOutcome.Escaped => Rays.AngleBetween(reference, result),
                    RayOutcome.Disc => Math.Abs(result.R - reference.R) / reference.R,
                    _ => 0,
                };
                meanError[i] += error;
            }

            count += reference.Outcome == RayOutcome.Horizon ? 0 : 1;
        }

        Assert.True(count > 30);
        double slope1 = Math.Log10(meanError[0] / meanError[1]) / 2;
        double slope2 = Math.Log10(meanError[1] / meanError[2]) / 2;
        Assert.InRange(slope1, 0.8, 1.2);
        Assert.InRange(slope2, 0.8, 1.2);
    }

    [Theory]
    [InlineData(TraceSettings.DefaultTolerance, 1e-6)]
    [InlineData(1e-10, 1e-8)]
    public void OrdinaryRaysMeetTheAccuracyTarget(double tolerance, double target)
    {
        // The targets: escape direction (rad) and disc radius (relative) against a converged solution.
        foreach ((double a, double inc, double alpha, double beta) in OrdinaryRays())
        {
            RayResult reference = Rays.Trace(a, 1000, inc, alpha, beta, discInner: 0, discOuter: 30, tolerance: 1e-14);
            RayResult result = Rays.Trace(a, 1000, inc, alpha, beta, discInner: 0, discOuter: 30, tolerance: tolerance);
            Assert.Equal(reference.Outcome, result.Outcome);
            Assert.Equal(reference.Crossings, result.Crossings);
            if (reference.Outcome == RayOutcome.Escaped)
            {
                Assert.True(Rays.AngleBetween(reference, result) < target);
            }
            else if (reference.Outcome == RayOutcome.Disc)
            {
                Assert.True(Math.Abs(result.R - reference.R) < target * reference.R);
            }
        }
    }
}
