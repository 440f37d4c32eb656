using System;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

/// <summary>The tracer against closed-form results that no code of ours produced.</summary>
public class AnalyticTests
{
    /// <summary>Bisects the impact parameter between capture and escape along a direction of the image plane.</summary>
    private static double CriticalImpactParameter(double r0, double inclination, double directionAngle, double tolerance)
    {
        double lo = 4.5, hi = 6.0;
        for (int i = 0; i < 40; i++)
        {
            double b = 0.5 * (lo + hi);
            RayResult result = Rays.Trace(0, r0, inclination, b * Math.Cos(directionAngle), b * Math.Sin(directionAngle), tolerance: tolerance);
            if (result.Outcome == RayOutcome.Horizon)
            {
                lo = b;
            }
            else
            {
                Assert.Equal(RayOutcome.Escaped, result.Outcome);
                hi = b;
            }
        }

        return 0.5 * (lo + hi);
    }

    [Theory]
    [InlineData(1000.0, 90.0, 0.0)]
    [InlineData(1000.0, 0.0, -1.5707963267948966)]
    [InlineData(1000.0, 60.0, 0.7)]
    [InlineData(10.0, 80.0, 2.0)]
    [InlineData(25.0, 30.0, -2.5)]
    [InlineData(1e6, 45.0, 4.0)]
    public void SchwarzschildCriticalImpactParameterIsThreeRootThree(double r0, double inclination, double direction)
    {
        // b = sqrt(alpha^2 + beta^2) = sqrt(lambda^2 + eta) is a constant of the ray, so b_c = 3 sqrt(3) at any r0.
        double b = CriticalImpactParameter(r0, inclination, direction, 1e-12);
        Assert.Equal(3 * Math.Sqrt(3), b, 1e-9);
    }

    /// <summary>Points on Bardeen's critical curve seen from inclination i, from the closed-form photon-orbit constants.</summary>
    private static (double Alpha, double Beta)[] CriticalCurve(double a, double inclination, int samples)
    {
        double theta0 = inclination * Math.PI / 180;
        double s = Math.Sin(theta0), c = Math.Cos(theta0);
        double rMin = Kerr.EquatorialPhotonOrbit(a, a >= 0), rMax = Kerr.EquatorialPhotonOrbit(a, a < 0);
        var points = new System.Collections.Generic.List<(double, double)>();
        for (int i = 0; i <= samples; i++)
        {
            double r = rMin + ((rMax - rMin) * i / samples);
            (double lambda, double eta) = Kerr.CriticalConstants(a, r);
            double beta2 = eta + (a * a * c * c) - (lambda * lambda * c * c / (s * s));
            if (beta2 <= 0)
            {
                continue;
            }

            points.Add((-lambda / s, Math.Sqrt(beta2)));
            points.Add((-lambda / s, -Math.Sqrt(beta2)));
        }

        return points.ToArray();
    }

    [Theory]
    [InlineData(0.9, 80.0, 1e-3)]
    [InlineData(0.9, 80.0, 1e-5)]
    [InlineData(0.9, 80.0, 1e-7)]
    [InlineData(-0.6, 45.0, 1e-5)]
    [InlineData(0.99, 17.0, 1e-7)]
    public void RaysJustOutsideBardeensCurveEscapeAndJustInsideFallIn(double a, double inclination, double epsilon)
    {
        (double Alpha, double Beta)[] curve = CriticalCurve(a, inclination, 12);
        Assert.True(curve.Length >= 8, "the visible part of the photon shell is sampled");
        double centreAlpha = 0;
        foreach ((double alpha, double _) in curve)
        {
            centreAlpha += alpha / curve.Length;
        }

        foreach ((double alpha, double beta) in curve)
        {
            // The shadow is convex, so scaling about an interior point moves a point off the curve to one side.
            double outsideAlpha = centreAlpha + ((1 + epsilon) * (alpha - centreAlpha));
            double insideAlpha = centreAlpha + ((1 - epsilon) * (alpha - centreAlpha));
            RayResult outside = Rays.Trace(a, 1000, inclination, outsideAlpha, (1 + epsilon) * beta);
            RayResult inside = Rays.Trace(a, 1000, inclination, insideAlpha, (1 - epsilon) * beta);
            Assert.Equal(RayOutcome.Escaped, outside.Outcome);
            Assert.Equal(RayOutcome.Horizon, inside.Outcome);

            // The ray winds round the photon shell: the count must not depend on the tolerance.
            RayResult outsideTight = Rays.Trace(a, 1000, inclination, outsideAlpha, (1 + epsilon) * beta, tolerance: TraceSettings.DefaultTolerance / 10);
            RayResult insideTight = Rays.Trace(a, 1000, inclination, insideAlpha, (1 - epsilon) * beta, tolerance: TraceSettings.DefaultTolerance / 10);
            Assert.Equal(outsideTight.Outcome, outside.Outcome);
            Assert.Equal(outsideTight.Crossings, outside.Crossings);
            Assert.Equal(insideTight.Outcome, inside.Outcome);
            Assert.Equal(insideTight.Crossings, inside.Crossings);
        }
    }

    [Theory]
    [InlineData(1e-3, 3)]
    [InlineData(1e-5, 5)]
    [InlineData(1e-7, 6)]
    public void NearCriticalSchwarzschildRaysFollowTheStrongDeflectionLimit(double epsilon, int expectedCrossings)
    {
        // Bozza 2002 (PRD 66, 103001), Schwarzschild: deflection = -ln(b/b_c - 1) + ln[216 (7 - 4 sqrt 3)] - pi,
        // with a next-order term of order epsilon ln(epsilon): the direction must approach the limit that fast.
        // A polar observer's ray stays in the meridian phi = 0 / pi; its polar angle sweeps psi = pi + deflection
        // (less arcsin(b/r0), negligible at r0 = 1e8), crossing the equator at psi = pi/2 + k pi.
        double bc = 3 * Math.Sqrt(3);
        double b = bc * (1 + epsilon);
        double deflection = -Math.Log(epsilon) + Math.Log(216 * (7 - (4 * Math.Sqrt(3)))) - Math.PI;
        double psi = Math.PI + deflection - Math.Asin(b / 1e8);
        RayResult result = Rays.Trace(0, 1e8, 0, 0, -b, tolerance: 1e-12);
        Assert.Equal(RayOutcome.Escaped, result.Outcome);
        Assert.Equal(expectedCrossings, (int)Math.Floor((psi - (Math.PI / 2)) / Math.PI) + 1);
        Assert.Equal(expectedCrossings, result.Crossings);
        double angle = Rays.AngleBetween(result.Theta, result.Phi, Math.Acos(Math.Cos(psi)), Math.Sin(psi) >= 0 ? 0 : Math.PI);
        Assert.True(angle < epsilon * Math.Abs(Math.Log(epsilon)), $"direction off the strong-deflection limit by {angle}");
    }

    [Theory]
    [InlineData(100.0, 3e-7)]
    [InlineData(1000.0, 1e-11)]
    [InlineData(10000.0, 1e-10)]
    public void WeakFieldDeflectionIsFourOverB(double b, double allowed)
    {
        // Schwarzschild deflection to fourth order (Keeton and Petters 2005, PRD 72, 104006, with M = 1):
        // 4/b + 15 pi/(4 b^2) + 128/(3 b^3) + 3465 pi/(64 b^4). Equatorial observer at r0 = 1e12, ray in the plane.
        // Allowances: the fifth-order term (~700/b^5) at b = 100; the integration error at tolerance 1e-13
        // (absolute in u, whose scale here is 1/b) at b = 1e4.
        double r0 = 1e12;
        RayResult result = Rays.Trace(0, r0, 90, b, 0, tolerance: 1e-13);
        Assert.Equal(RayOutcome.Escaped, result.Outcome);
        Assert.Equal(0, result.Crossings);
        Assert.Equal(Math.PI / 2, result.Theta, 1e-12);
        double deflection = -result.Phi - Math.PI + Math.Asin(b / r0);
        double expected = (4 / b) + (15 * Math.PI / (4 * b * b)) + (128 / (3 * b * b * b)) + (3465 * Math.PI / (64 * b * b * b * b));
        Assert.Equal(expected, deflection, allowed);
    }

    [Fact]
    public void KerrWeakFieldDeflectionIsLessForProgradeRays()
    {
        // Equatorial Kerr: deflection = 4/b + 15 pi/(4 b^2) -/+ 4a/b^2 + O(b^-3) (Sereno and De Luca 2006,
        // PRD 74, 123009), prograde (lambda > 0, alpha < 0 here) deflected less: the difference is 8a/b^2.
        double a = 0.9, b = 1000, r0 = 1e12;
        RayResult prograde = Rays.Trace(a, r0, 90, -b, 0, tolerance: 1e-13);
        RayResult retrograde = Rays.Trace(a, r0, 90, b, 0, tolerance: 1e-13);
        double dPro = prograde.Phi - Math.PI + Math.Asin(b / r0);
        double dRetro = -retrograde.Phi - Math.PI + Math.Asin(b / r0);
        Assert.Equal(8 * a / (b * b), dRetro - dPro, 1e-7);
        Assert.Equal(4 / b, 0.5 * (dPro + dRetro), 2e-5);
    }

    [Theory]
    [InlineData(1e4, 4e-6)]
    [InlineData(1e6, 1e-7)]
    public void FiniteDistanceWeakFieldSweep(double r0, double allowed)
    {
        // First-order orbit u = sin(phi)/b + (1 + cos^2 phi)/b^2 from an observer at u0 = 1/r0 (x = b u0):
        // total sweep = pi - arcsin(x) + [2 + (2 - x^2)/sqrt(1 - x^2)]/b, plus the second- and third-order
        // terms of the infinite-distance deflection (their x-dependence is below the allowance).
        double b = 500;
        double x = b / r0;
        RayResult result = Rays.Trace(0, r0, 90, b, 0, tolerance: 1e-12);
        double sweep = -result.Phi;
        double expected = Math.PI - Math.Asin(x) + ((2 + ((2 - (x * x)) / Math.Sqrt(1 - (x * x)))) / b)
            + (15 * Math.PI / (4 * b * b)) + (128 / (3 * b * b * b));
        Assert.Equal(expected, sweep, allowed);
    }
}
