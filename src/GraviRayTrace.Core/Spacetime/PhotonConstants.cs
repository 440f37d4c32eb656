using System;
using System.Runtime.CompilerServices;

namespace GraviRayTrace.Spacetime;

/// <summary>
/// The constants of motion of a photon in Kerr with E = 1: lambda = L/E and eta = Q/E^2 (Carter's
/// constant), with the radial and polar potentials of the separated equations (Carter 1968;
/// Gralla and Lupsasca 2020, PRD 101, 044032, eqs. 8-9):
/// R(r) = (r^2 + a^2 - a lambda)^2 - Delta [eta + (lambda - a)^2],
/// Theta(theta) = eta + a^2 cos^2 theta - lambda^2 cot^2 theta.
/// With u = 1/r the radial potential becomes the quartic U(u) = u^4 R(1/u)
/// = 1 + (a^2 - eta - lambda^2) u^2 + 2 [eta + (lambda - a)^2] u^3 - a^2 eta u^4.
/// </summary>
public readonly struct PhotonConstants
{
    /// <summary>Creates photon constants.</summary>
    /// <param name="spin">a.</param>
    /// <param name="lambda">L/E.</param>
    /// <param name="eta">Q/E^2.</param>
    public PhotonConstants(double spin, double lambda, double eta)
    {
        Spin = spin;
        Lambda = lambda;
        Eta = eta;
        double a2 = spin * spin;
        A2 = a2;
        Lambda2 = lambda * lambda;
        double lma = lambda - spin;
        U2 = a2 - eta - (lambda * lambda);
        U3 = 2 * (eta + (lma * lma));
        U4 = -a2 * eta;
    }

    /// <summary>Gets the spin a.</summary>
    public double Spin { get; }

    /// <summary>Gets lambda = L/E.</summary>
    public double Lambda { get; }

    /// <summary>Gets eta = Q/E^2.</summary>
    public double Eta { get; }

    /// <summary>Gets a^2.</summary>
    public double A2 { get; }

    /// <summary>Gets lambda^2.</summary>
    public double Lambda2 { get; }

    /// <summary>Gets the u^2 coefficient of U(u).</summary>
    public double U2 { get; }

    /// <summary>Gets the u^3 coefficient of U(u).</summary>
    public double U3 { get; }

    /// <summary>Gets the u^4 coefficient of U(u).</summary>
    public double U4 { get; }

    /// <summary>
    /// Constants of the ray through Bardeen's image-plane point (alpha, beta) of an observer at polar
    /// angle theta0 (Bardeen 1973; Cunningham and Bardeen 1973): lambda = -alpha sin theta0,
    /// eta = beta^2 + (alpha^2 - a^2) cos^2 theta0.
    /// </summary>
    /// <param name="spin">a.</param>
    /// <param name="sinTheta0">sin theta0 (exactly 0 on the axis).</param>
    /// <param name="cosTheta0">cos theta0.</param>
    /// <param name="alpha">Horizontal image coordinate, M (positive toward the observer's right, where +phi points).</param>
    /// <param name="beta">Vertical image coordinate, M (positive toward the north pole).</param>
    /// <returns>The constants.</returns>
    public static PhotonConstants FromImagePlane(double spin, double sinTheta0, double cosTheta0, double alpha, double beta)
    {
        double lambda = -alpha * sinTheta0;
        double eta = (beta * beta) + (((alpha * alpha) - (spin * spin)) * cosTheta0 * cosTheta0);
        return new PhotonConstants(spin, lambda, eta);
    }

    /// <summary>U(u) = u^4 R(1/u).</summary>
    /// <param name="u">1/r.</param>
    /// <returns>The radial potential in u.</returns>
    public double RadialPotential(double u)
    {
        double u2 = u * u;
        return 1 + (u2 * (U2 + (u * (U3 + (u * U4)))));
    }

    /// <summary>dU/du.</summary>
    /// <param name="u">1/r.</param>
    /// <returns>U'(u).</returns>
    public double RadialPotentialDerivative(double u) => u * ((2 * U2) + (u * ((3 * U3) + (4 * U4 * u))));

    /// <summary>
    /// Theta(theta) = eta + a^2 cos^2 - lambda^2 cos^2 / sin^2 (Gralla and Lupsasca 2020, eq. 9), from the
    /// angle's cosine and 1 / sin^2, so that the ODE system and its projection share one expression.
    /// </summary>
    /// <param name="cos">cos theta.</param>
    /// <param name="inverseSin2">1 / sin^2 theta.</param>
    /// <returns>The polar potential.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public double PolarPotential(double cos, double inverseSin2)
    {
        double c2 = cos * cos;
        double lambdaTerm = Lambda2 == 0 ? 0 : Lambda2 * c2 * inverseSin2;
        return Eta + (A2 * c2) - lambdaTerm;
    }

    /// <summary>
    /// Theta'(theta)/2 = -a^2 sin cos + lambda^2 cos / sin^3: the polar force of the second-order equations. For
    /// lambda = 0 the second term is exactly 0, so rays through the pole stay finite there (0 * inf would be NaN).
    /// </summary>
    /// <param name="sin">sin theta.</param>
    /// <param name="cos">cos theta.</param>
    /// <param name="inverseSin2">1 / sin^2 theta.</param>
    /// <returns>dp_theta / d lambda_M.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public double PolarForce(double sin, double cos, double inverseSin2)
    {
        double lambdaForce = Lambda2 == 0 ? 0 : Lambda2 * cos * inverseSin2 / sin;
        return (-A2 * sin * cos) + lambdaForce;
    }

    /// <summary>
    /// The Mino-time period of the polar motion, exact: with z = cos^2 theta the polar equation is
    /// (d cos theta / d lambda_M)^2 = a^2 (z+ - z)(z - z-), z+- the roots of a^2 z^2 + (eta + lambda^2 - a^2) z - eta = 0.
    /// For eta &gt; 0 the ray crosses the equator twice per period, half a period apart, and
    /// period = 4 K(k) / D^(1/4), k^2 = a^2 z+ / sqrt(D), D = (eta + lambda^2 - a^2)^2 + 4 a^2 eta
    /// (a = 0: 2 pi / sqrt(eta + lambda^2)). For eta &lt; 0 (vortical rays, confined to one hemisphere)
    /// period = 2 K(k') / sqrt(a^2 z+), k'^2 = (z+ - z-) / z+. For eta = 0: infinity.
    /// </summary>
    /// <returns>The period of cos theta in Mino time.</returns>
    public double MinoPolarPeriod()
    {
        double a2 = Spin * Spin;
        double eta = Eta;
        double big = eta + (Lambda * Lambda) - a2;
        double d = (big * big) + (4 * a2 * eta);
        if (eta == 0 || !(d > 0))
        {
            return double.PositiveInfinity;
        }

        double sqrtD = Math.Sqrt(d);
        if (eta > 0)
        {
            // k^2 = (sqrtD - big) / (2 sqrtD), written without cancellation for either sign of big.
            double k2 = big > 0 ? 2 * a2 * eta / ((sqrtD + big) * sqrtD) : (sqrtD - big) / (2 * sqrtD);
            return 4 * EllipticK(k2) / Math.Sqrt(sqrtD);
        }

        // eta < 0 needs a2 > lambda^2, so big < 0: a^2 z+ = (sqrtD - big)/2 and z+ - z- = sqrtD / a^2.
        double a2zPlus = 0.5 * (sqrtD - big);
        double m = sqrtD / a2zPlus;
        return 2 * EllipticK(m) / Math.Sqrt(a2zPlus);
    }

    /// <summary>Complete elliptic integral of the first kind K(m), m = k^2, by the arithmetic-geometric mean.</summary>
    /// <param name="m">The parameter, 0 &lt;= m &lt; 1.</param>
    /// <returns>K(m).</returns>
    public static double EllipticK(double m)
    {
        double x = 1;
        double y = Math.Sqrt(1 - m);
        for (int i = 0; i < 64 && x != y; i++)
        {
            double mean = 0.5 * (x + y);
            y = Math.Sqrt(x * y);
            if (mean == x)
            {
                break;
            }

            x = mean;
        }

        return Math.PI / (2 * x);
    }
}
