using System;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Spacetime;

/// <summary>
/// Closed-form quantities of the Kerr spacetime in Boyer-Lindquist coordinates, geometric units
/// G = c = M = 1. The spin a lies in (-1, 1); a &lt; 0 means the hole turns toward -phi.
/// "Prograde" always means co-rotating with the hole, so results depend on |a| only.
/// </summary>
public static class Kerr
{
    /// <summary>Checks a spin value and names what is wrong with it.</summary>
    /// <param name="a">The spin.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? ValidateSpin(double a)
    {
        if (!double.IsFinite(a))
        {
            return "spin must be a finite number";
        }

        return Math.Abs(a) < 1 ? null : "|spin| must be < 1";
    }

    /// <summary>Outer horizon r+ = 1 + sqrt(1 - a^2), the larger root of Delta = r^2 - 2r + a^2.</summary>
    /// <param name="a">The spin.</param>
    /// <returns>r+.</returns>
    public static double OuterHorizon(double a) => 1 + Math.Sqrt((1 - a) * (1 + a));

    /// <summary>Inner (Cauchy) horizon r- = 1 - sqrt(1 - a^2).</summary>
    /// <param name="a">The spin.</param>
    /// <returns>r-.</returns>
    public static double InnerHorizon(double a) => 1 - Math.Sqrt((1 - a) * (1 + a));

    /// <summary>Outer boundary of the ergoregion, the root of g_tt = 0: r = 1 + sqrt(1 - a^2 cos^2 theta).</summary>
    /// <param name="a">The spin.</param>
    /// <param name="theta">Polar angle, radians.</param>
    /// <returns>The ergosurface radius.</returns>
    public static double Ergosphere(double a, double theta)
    {
        double c = Math.Cos(theta);
        return 1 + Math.Sqrt(1 - (a * a * c * c));
    }

    /// <summary>
    /// Radius of the innermost stable circular orbit, Bardeen, Press and Teukolsky 1972, ApJ 178, 347, eq. (2.21):
    /// r = 3 + Z2 -/+ sqrt((3 - Z1)(3 + Z1 + 2 Z2)), Z1 = 1 + (1 - a^2)^(1/3) [(1 + a)^(1/3) + (1 - a)^(1/3)],
    /// Z2 = sqrt(3 a^2 + Z1^2); upper sign prograde.
    /// </summary>
    /// <param name="a">The spin.</param>
    /// <param name="prograde">True for an orbit co-rotating with the hole.</param>
    /// <returns>The ISCO radius.</returns>
    public static double Isco(double a, bool prograde)
    {
        double s = Math.Abs(a);
        double z1 = 1 + (DetMath.Cbrt((1 - s) * (1 + s)) * (DetMath.Cbrt(1 + s) + DetMath.Cbrt(1 - s)));
        double z2 = Math.Sqrt((3 * s * s) + (z1 * z1));
        double root = Math.Sqrt((3 - z1) * (3 + z1 + (2 * z2)));
        return prograde ? 3 + z2 - root : 3 + z2 + root;
    }

    /// <summary>
    /// Radius of the circular equatorial photon orbit, 2 {1 + cos[(2/3) arccos(-/+|a|)]} (Bardeen, Press
    /// and Teukolsky 1972, eq. 2.18); upper sign prograde.
    /// </summary>
    /// <param name="a">The spin.</param>
    /// <param name="prograde">True for the co-rotating orbit.</param>
    /// <returns>The orbit radius.</returns>
    public static double EquatorialPhotonOrbit(double a, bool prograde)
    {
        double s = Math.Abs(a);
        return 2 * (1 + Math.Cos(2.0 / 3.0 * Math.Acos(prograde ? -s : s)));
    }

    /// <summary>
    /// Constants of the spherical photon orbit at radius r (Bardeen 1973, in "Black Holes", Les Houches;
    /// Gralla and Lupsasca 2020, PRD 101, 044032, eq. 40):
    /// lambda = a + (r/a)[r - 2 Delta/(r - 1)], eta = (r^3/a^2)[4 Delta/(r - 1)^2 - r].
    /// Defined for a != 0 and r in the photon shell between the two equatorial orbits.
    /// </summary>
    /// <param name="a">The spin, not zero.</param>
    /// <param name="r">The orbit radius.</param>
    /// <returns>(lambda, eta) = (L/E, Q/E^2).</returns>
    public static (double Lambda, double Eta) CriticalConstants(double a, double r)
    {
        if (a == 0)
        {
            throw new ArgumentOutOfRangeException(nameof(a), "the critical curve of a = 0 is the circle b = 3 sqrt(3)");
        }

        double delta = (r * r) - (2 * r) + (a * a);
        double rm1 = r - 1;
        double lambda = a + (r / a * (r - (2 * delta / rm1)));
        double eta = r * r * r / (a * a) * ((4 * delta / (rm1 * rm1)) - r);
        return (lambda, eta);
    }
}
