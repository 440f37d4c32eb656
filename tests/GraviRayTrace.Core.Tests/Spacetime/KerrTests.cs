using System;
using GraviRayTrace.Spacetime;
using Xunit;

namespace GraviRayTrace.Tests.Spacetime;

public class KerrTests
{
    public static TheoryData<double> Spins => new() { 0.0, 0.3, -0.5, 0.9, 0.999, -0.99999 };

    [Theory]
    [MemberData(nameof(Spins))]
    public void OuterHorizonIsTheLargerRootOfDelta(double a)
    {
        double r = Kerr.OuterHorizon(a);
        Assert.Equal(0, (r * r) - (2 * r) + (a * a), 1e-12);
        Assert.True(r >= 1 && r <= 2);
        Assert.True(r > Kerr.InnerHorizon(a) || a == 0 ? true : false);
    }

    [Theory]
    [MemberData(nameof(Spins))]
    public void ErgosurfaceIsWhereGttVanishes(double a)
    {
        // g_tt = -(1 - 2r/Sigma): zero where r^2 - 2r + a^2 cos^2(theta) = 0; it touches the horizon on the axis.
        foreach (double theta in new[] { 0.0, 0.4, 1.0, Math.PI / 2, 2.5 })
        {
            double r = Kerr.Ergosphere(a, theta);
            double c = Math.Cos(theta);
            Assert.Equal(0, (r * r) - (2 * r) + (a * a * c * c), 1e-12);
        }

        Assert.Equal(2, Kerr.Ergosphere(a, Math.PI / 2), 1e-15);
        Assert.Equal(Kerr.OuterHorizon(a), Kerr.Ergosphere(a, 0), 1e-15);
    }

    [Fact]
    public void IscoHasItsKnownLimits()
    {
        Assert.Equal(6, Kerr.Isco(0, true), 1e-14);
        Assert.Equal(6, Kerr.Isco(0, false), 1e-14);
        Assert.Equal(9, Kerr.Isco(1 - 1e-15, false), 1e-4);
        Assert.Equal(1, Kerr.Isco(1 - 1e-15, true), 1e-4);
        Assert.Equal(Kerr.Isco(0.7, true), Kerr.Isco(-0.7, true));
    }

    [Theory]
    [InlineData(0.0, true)]
    [InlineData(0.5, true)]
    [InlineData(0.5, false)]
    [InlineData(0.9, true)]
    [InlineData(0.9, false)]
    [InlineData(0.99, true)]
    public void IscoIsTheMinimumOfTheCircularOrbitEnergy(double a, bool prograde)
    {
        // Independent of eq. 2.21: the ISCO is where the specific energy of circular orbits (BPT eq. 2.12),
        // E = (r^1.5 - 2 r^0.5 +- a) / (r^0.75 sqrt(r^1.5 - 3 r^0.5 +- 2a)), is least.
        double s = prograde ? a : -a;
        double Energy(double r)
        {
            double sq = Math.Sqrt(r);
            return ((r * sq) - (2 * sq) + s) / (Math.Pow(r, 0.75) * Math.Sqrt((r * sq) - (3 * sq) + (2 * s)));
        }

        // Golden-section search on [photon orbit + eps, 20].
        double lo = Kerr.EquatorialPhotonOrbit(a, prograde) + 1e-6, hi = 20;
        double g = (Math.Sqrt(5) - 1) / 2;
        for (int i = 0; i < 200; i++)
        {
            double m1 = hi - (g * (hi - lo)), m2 = lo + (g * (hi - lo));
            if (Energy(m1) < Energy(m2))
            {
                hi = m2;
            }
            else
            {
                lo = m1;
            }
        }

        // A minimum is flat: the energy fixes its place only to about sqrt(machine epsilon).
        Assert.Equal(Kerr.Isco(a, prograde), 0.5 * (lo + hi), 1e-5);
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(0.5)]
    [InlineData(0.9)]
    [InlineData(0.999)]
    public void EquatorialPhotonOrbitsAreDoubleRootsOfTheRadialPotential(double a)
    {
        Assert.Equal(3, Kerr.EquatorialPhotonOrbit(0, true), 1e-14);
        foreach (bool prograde in new[] { true, false })
        {
            double r = Kerr.EquatorialPhotonOrbit(a, prograde);

            // Equatorial circular photons have eta = 0 and b = lambda with R(r) = R'(r) = 0;
            // eliminating lambda gives r^(3/2) - 3 r^(1/2) +- 2a = 0 (BPT eq. 2.18 before solving).
            double sq = Math.Sqrt(r);
            Assert.Equal(0, (r * sq) - (3 * sq) + (prograde ? 2 * a : -2 * a), 1e-12);
            if (a != 0)
            {
                // And Bardeen's spherical-orbit constants at that radius give eta = 0: the orbit is in the plane.
                (double _, double eta) = Kerr.CriticalConstants(prograde ? a : -a, r);
                Assert.Equal(0, eta, 1e-9);
            }
        }
    }

    [Theory]
    [InlineData(0.3)]
    [InlineData(0.9)]
    [InlineData(-0.7)]
    [InlineData(0.99999)]
    public void CriticalConstantsMakeADoubleRootOfTheRadialPotential(double a)
    {
        // Bardeen's curve from its closed form, checked against the potential of the geodesic equations.
        double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
        for (int i = 1; i < 20; i++)
        {
            double r = rMin + ((rMax - rMin) * i / 20);
            (double lambda, double eta) = Kerr.CriticalConstants(a, r);
            var photon = new PhotonConstants(a, lambda, eta);
            double u = 1 / r;
            double scale = 1 + Math.Abs(photon.U2) + Math.Abs(photon.U3) + Math.Abs(photon.U4);
            Assert.Equal(0, photon.RadialPotential(u) / scale, 1e-12);
            Assert.Equal(0, photon.RadialPotentialDerivative(u) / scale, 1e-12);
            Assert.True(eta >= -1e-9, "spherical photon orbits outside the horizon have eta >= 0");
        }
    }

    [Fact]
    public void CriticalCurveTendsToTheSchwarzschildCircle()
    {
        // lambda^2 + eta -> 27 (b = 3 sqrt 3) as a -> 0, at any orbit radius in the shrinking shell.
        double a = 1e-5;
        (double lambda, double eta) = Kerr.CriticalConstants(a, 3 + (1e-6 * 0.3));
        Assert.Equal(27, (lambda * lambda) + eta, 1e-3);
    }
}
