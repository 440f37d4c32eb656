using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;
using Xunit;

namespace GraviRayTrace.Tests.Spacetime;

public class PhotonConstantsTests
{
    [Theory]
    [InlineData(0.9, 80.0, 3.0, -2.0)]
    [InlineData(-0.5, 30.0, -7.0, 0.5)]
    [InlineData(0.999, 179.0, 1.0, 1.0)]
    public void PolarPotentialAtTheObserverIsBetaSquared(double a, double inclination, double alpha, double beta)
    {
        double theta = inclination * Math.PI / 180;
        var photon = PhotonConstants.FromImagePlane(a, Math.Sin(theta), Math.Cos(theta), alpha, beta);
        Assert.Equal(beta * beta, photon.PolarPotential(Math.Cos(theta), 1 / (Math.Sin(theta) * Math.Sin(theta))), 1e-12);
        Assert.Equal(-alpha * Math.Sin(theta), photon.Lambda, 1e-15);
    }

    [Theory]
    [InlineData(0.9, 80.0)]
    [InlineData(0.999, 5.0)]
    [InlineData(-0.5, 120.0)]
    [InlineData(0.0, 45.0)]
    public void ThePolarMomentumBoundHoldsOverTheWholePolarRange(double a, double inclination)
    {
        // Theta(theta) over the whole range the ray can reach, for image-plane points round the shadow and far out:
        // never above PolarMomentumBound².
        double theta0 = inclination * Math.PI / 180;
        double largestRatio = 0;
        for (int k = 0; k < 64; k++)
        {
            double angle = 2 * Math.PI * k / 64, radius = 2 + (k % 7 * 3);
            var photon = PhotonConstants.FromImagePlane(a, Math.Sin(theta0), Math.Cos(theta0), radius * Math.Cos(angle), radius * Math.Sin(angle));
            double bound2 = photon.PolarMomentumBound * photon.PolarMomentumBound;
            for (int j = 1; j < 2000; j++)
            {
                double theta = Math.PI * j / 2000;
                double potential = photon.PolarPotential(Math.Cos(theta), 1 / (Math.Sin(theta) * Math.Sin(theta)));
                Assert.True(potential <= bound2 * (1 + 1e-14), $"Theta = {potential} above {bound2} at theta {theta} (ray {k})");
                largestRatio = Math.Max(largestRatio, potential / bound2);
            }
        }

        // The bound is tight enough to be the swing's size: some ray comes within 1 % of it.
        Assert.True(largestRatio > 0.99, $"the largest Theta reached only {largestRatio} of the bound");
    }

    [Fact]
    public void RadialPotentialInUIsR()
    {
        // U(u) = u^4 R(1/u) with R(r) = (r^2 + a^2 - a lambda)^2 - Delta (eta + (lambda - a)^2).
        var photon = new PhotonConstants(0.7, 2.5, 11.0);
        foreach (double r in new[] { 1.8, 3.0, 10.0, 1000.0 })
        {
            double delta = (r * r) - (2 * r) + 0.49;
            double big = (r * r) + 0.49 - (0.7 * 2.5);
            double radial = (big * big) - (delta * (11.0 + ((2.5 - 0.7) * (2.5 - 0.7))));
            Assert.Equal(radial / (r * r * r * r), photon.RadialPotential(1 / r), 1e-13);
        }
    }

    [Theory]
    [InlineData(0.6)]
    [InlineData(0.9)]
    [InlineData(-0.95)]
    [InlineData(0.999)]
    public void RadialPositivityIsNeverClaimedWhereThePotentialHasARoot(double a)
    {
        // Bardeen's critical constants make a double root at the orbit's radius (a test above); a larger eta lowers U
        // everywhere outside the horizon (dU/deta = -u^4 Delta), so it has two roots there. Neither may pass.
        double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
        double uStop = 1 / (Kerr.OuterHorizon(a) * (1 + 1e-6));
        for (int i = 0; i <= 10; i++)
        {
            double r = rMin + ((rMax - rMin) * i / 10);
            (double lambda, double eta) = Kerr.CriticalConstants(a, r);
            foreach (double factor in new[] { 1.0, 1 + 1e-9, 1 + 1e-3 })
            {
                var photon = new PhotonConstants(a, lambda, eta * factor);
                Assert.False(photon.RadialPotentialPositive(1 / (rMax + 1), uStop), $"a = {a}, r = {r}, eta x {factor}");
            }
        }

        // And plainly: Schwarzschild rays with b above 3 sqrt 3 turn at a root outside r = 3 (U = 1 - b^2 u^2 + 2 b^2 u^3).
        foreach (double b in new[] { 3 * Math.Sqrt(3) * (1 + 1e-12), 5.3, 8.0 })
        {
            Assert.False(new PhotonConstants(0, b, 0).RadialPotentialPositive(1.0 / 6, 0.5), $"b = {b}");
        }
    }

    [Theory]
    [InlineData(0.6)]
    [InlineData(0.9)]
    [InlineData(-0.95)]
    [InlineData(0.999)]
    public void RadialPositivityIsProvenForRaysInsideTheCriticalCurve(double a)
    {
        // A smaller eta than the critical one raises U everywhere outside the horizon, so its double root lifts off:
        // U > 0 from the orbits down to the horizon, and the proof must find it (down to 1e-3 below the curve).
        double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
        double uStop = 1 / (Kerr.OuterHorizon(a) * (1 + 1e-6));
        for (int i = 1; i < 10; i++)
        {
            double r = rMin + ((rMax - rMin) * i / 10);
            (double lambda, double eta) = Kerr.CriticalConstants(a, r);
            var photon = new PhotonConstants(a, lambda, eta * (1 - 1e-3));
            Assert.True(photon.RadialPotentialPositive(1 / (rMax + 1), uStop), $"a = {a}, r = {r}");
        }

        // Schwarzschild: b below 3 sqrt 3, from r = 6 to the horizon.
        foreach (double b in new[] { 0.0, 2.0, 5.0, 3 * Math.Sqrt(3) * (1 - 1e-3) })
        {
            Assert.True(new PhotonConstants(0, b, 0).RadialPotentialPositive(1.0 / 6, 0.5), $"b = {b}");
        }
    }

    [Theory]
    [InlineData(0.0, 3.0, 20.0)]
    [InlineData(0.9, -2.0, 30.0)]
    [InlineData(0.9, 4.0, 0.001)]
    [InlineData(0.99, 0.0, 5.0)]
    [InlineData(0.9, 0.2, -0.1)]
    public void MinoPolarPeriodMatchesTheIntegratedPolarMotion(double a, double lambda, double eta)
    {
        // Integrate d cos(theta)/d lambda_M from the closed form's roots: the time for cos(theta) to return
        // to its start with the same sign of velocity is the period.
        var photon = new PhotonConstants(a, lambda, eta);
        double period = photon.MinoPolarPeriod();
        var system = new PolarOnly(photon);
        double chi0 = eta > 0 ? Math.PI / 2 : Math.Acos(Math.Sqrt(0.5 * ((a * a) - eta - (lambda * lambda)) / (a * a)));
        (double s, double c) = DetMath.SinCos(chi0);
        double p0 = Math.Sqrt(Math.Max(0, photon.PolarPotential(c, 1 / (s * s))));

        // Integrate [chi, p] for exactly one period with fixed small steps; it must return to the start.
        int steps = 20_000;
        // Compare on the circle: a lambda = 0 ray passes the poles, so its theta gains 2 pi per period.
        double endChi = Numerics.Integrate.Fixed(system, Numerics.Vec2.Of(chi0, p0), period / steps, steps);
        Assert.Equal(Math.Cos(chi0), Math.Cos(endChi), 1e-7);
        Assert.Equal(Math.Sin(chi0), Math.Sin(endChi), 1e-7);

        // And not before: at half a period (eta > 0) it is at the mirror image, not the start.
        if (eta > 0 && lambda != 0)
        {
            double halfChi = Numerics.Integrate.Fixed(system, Numerics.Vec2.Of(chi0, p0), period / 2 / steps, steps);
            Assert.Equal(Math.PI / 2, halfChi, 1e-7);
        }
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(0.3)]
    [InlineData(0.9)]
    public void EllipticKHasKnownValues(double m)
    {
        // K(m) = integral_0^(pi/2) dt / sqrt(1 - m sin^2 t), by a fine midpoint rule.
        double sum = 0;
        int n = 200_000;
        for (int i = 0; i < n; i++)
        {
            double t = (i + 0.5) * (Math.PI / 2) / n;
            sum += 1 / Math.Sqrt(1 - (m * Math.Sin(t) * Math.Sin(t)));
        }

        Assert.Equal(sum * (Math.PI / 2) / n, PhotonConstants.EllipticK(m), 1e-12);
    }

    /// <summary>The polar half of the Kerr system, in BL theta (not mirrored), for the period test.</summary>
    private readonly struct PolarOnly : IOdeSystem<Numerics.Vec2>
    {
        private readonly double _a2;
        private readonly double _lambda2;

        public PolarOnly(PhotonConstants photon)
        {
            _a2 = photon.Spin * photon.Spin;
            _lambda2 = photon.Lambda * photon.Lambda;
        }

        public static int Dimension => 2;

        public void Evaluate(in Numerics.Vec2 y, ref Numerics.Vec2 dydt)
        {
            (double s, double c) = DetMath.SinCos(y[0]);
            dydt[0] = y[1];
            dydt[1] = (-_a2 * s * c) + (_lambda2 == 0 ? 0 : _lambda2 * c / (s * s * s));
        }

        public double Project(ref Numerics.Vec2 y) => 0;

        public double Threshold(int index) => 0;
    }
}
