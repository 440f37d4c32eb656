using System;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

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
public readonly struct PhotonConstants : IPhotonCoefficients<Lane1>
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
    /// Gets a bound of |p_θ| along the ray: sqrt(eta + a²), since Θ(θ) = eta + a² cos²θ - lambda² cot²θ is at most
    /// eta + a² (0 where that is negative, which no real ray has).
    /// </summary>
    public double PolarMomentumBound => Math.Sqrt(Math.Max(0, Eta + A2));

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
    public double RadialPotential(double u) => KerrEquations.RadialPotential<Lane1, PhotonConstants>(this, u).Value;

    /// <summary>
    /// Whether U(u) &gt; 0 on the whole of [<paramref name="uLo"/>, <paramref name="uHi"/>], proven: the quartic's
    /// Bernstein coefficients on the interval bound it from below (their minimum is at most U's), so when all are
    /// positive by more than their rounding error, so is U; else the interval is halved, at most
    /// <see cref="PositivityDepth"/> times. False means not proven, not that U has a root there.
    /// </summary>
    /// <remarks>
    /// A photon moves in u only where U &gt;= 0 and turns only at a root of U (Mino time: (du/dλ)² = U(u)), so a
    /// ray moving inward through uLo with U &gt; 0 on the interval reaches uHi without turning.
    /// </remarks>
    /// <param name="uLo">The interval's start.</param>
    /// <param name="uHi">Its end, above <paramref name="uLo"/>.</param>
    /// <returns>True when U is proven positive on the interval.</returns>
    public bool RadialPotentialPositive(double uLo, double uHi)
    {
        // Rounding: every Taylor and Bernstein coefficient is a short sum of terms no larger than this scale.
        double scale = 1 + (uHi * uHi * (Math.Abs(U2) + (uHi * (Math.Abs(U3) + (uHi * Math.Abs(U4))))));
        return RadialPotentialPositive(uLo, uHi, 1e-12 * scale, 0);
    }

    /// <summary>How many times <see cref="RadialPotentialPositive(double, double)"/> may halve its interval.</summary>
    public const int PositivityDepth = 6;

    private bool RadialPotentialPositive(double uLo, double uHi, double margin, int depth)
    {
        // U(uLo + w s) = sum c_j s^j with c_j = U^(j)(uLo) w^j / j!.
        double u = uLo, w = uHi - uLo;
        double c0 = RadialPotential(u);
        double c1 = u * ((2 * U2) + (u * ((3 * U3) + (4 * U4 * u)))) * w;
        double c2 = (U2 + (u * ((3 * U3) + (6 * U4 * u)))) * w * w;
        double c3 = (U3 + (4 * U4 * u)) * w * w * w;
        double c4 = U4 * w * w * w * w;
        double b4 = c0 + c1 + c2 + c3 + c4;
        if (!(c0 > margin && b4 > margin))
        {
            // An end is no higher than the margin: U there is (nearly) a root, or negative.
            return false;
        }

        // The degree-4 Bernstein coefficients b_k = sum_j C(k, j) / C(4, j) c_j.
        double b1 = c0 + (0.25 * c1);
        double b2 = c0 + (0.5 * c1) + (c2 / 6);
        double b3 = c0 + (0.75 * c1) + (0.5 * c2) + (0.25 * c3);
        if (b1 > margin && b2 > margin && b3 > margin)
        {
            return true;
        }

        if (depth >= PositivityDepth)
        {
            return false;
        }

        double mid = uLo + (0.5 * w);
        return RadialPotentialPositive(uLo, mid, margin, depth + 1) && RadialPotentialPositive(mid, uHi, margin, depth + 1);
    }

    /// <summary>dU/du.</summary>
    /// <param name="u">1/r.</param>
    /// <returns>U'(u).</returns>
    public double RadialPotentialDerivative(double u) => KerrEquations.RadialPotentialDerivative<Lane1, PhotonConstants>(this, u).Value;

    /// <summary>
    /// Theta(theta) = eta + a^2 cos^2 - lambda^2 cos^2 / sin^2 (Gralla and Lupsasca 2020, eq. 9), from the
    /// angle's cosine and 1 / sin^2, so that the ODE system and its projection share one expression.
    /// </summary>
    /// <param name="cos">cos theta.</param>
    /// <param name="inverseSin2">1 / sin^2 theta.</param>
    /// <returns>The polar potential.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public double PolarPotential(double cos, double inverseSin2) => KerrEquations.PolarPotential<Lane1, PhotonConstants>(this, cos, inverseSin2).Value;

    /// <summary>
    /// Theta'(theta)/2 = -a^2 sin cos + lambda^2 cos / sin^3: the polar force of the second-order equations. For
    /// lambda = 0 the second term is exactly 0, so rays through the pole stay finite there (0 * inf would be NaN).
    /// </summary>
    /// <param name="sin">sin theta.</param>
    /// <param name="cos">cos theta.</param>
    /// <param name="inverseSin">1 / sin theta.</param>
    /// <param name="inverseSin2">1 / sin^2 theta, as the square of <paramref name="inverseSin"/>.</param>
    /// <returns>dp_theta / d lambda_M.</returns>
    /// <remarks>
    /// 1 / sin^3 as a product of the one reciprocal: a division is the dearest operation of the right-hand side (16
    /// cycles a register on this Xeon, against 4 for a product), and one less changes the result by about an ulp.
    /// </remarks>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public double PolarForce(double sin, double cos, double inverseSin, double inverseSin2) => KerrEquations.PolarForce<Lane1, PhotonConstants>(this, sin, cos, inverseSin, inverseSin2).Value;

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

    // The coefficients read as one lane, derived here only: the potentials above read them, and PhotonCoefficients keeps
    // a copy for the ODE system's many evaluations.
    Lane1 IPhotonCoefficients<Lane1>.A => Spin;

    Lane1 IPhotonCoefficients<Lane1>.A2 => A2;

    Lane1 IPhotonCoefficients<Lane1>.Lambda => Lambda;

    Lane1 IPhotonCoefficients<Lane1>.ALambda => Spin * Lambda;

    Lane1 IPhotonCoefficients<Lane1>.Lambda2 => Lambda2;

    Lane1 IPhotonCoefficients<Lane1>.Eta => Eta;

    Lane1 IPhotonCoefficients<Lane1>.U2 => U2;

    Lane1 IPhotonCoefficients<Lane1>.U3 => U3;

    Lane1 IPhotonCoefficients<Lane1>.U4 => U4;

    Lane1 IPhotonCoefficients<Lane1>.C1 => U2;

    Lane1 IPhotonCoefficients<Lane1>.C2 => 1.5 * U3;

    Lane1 IPhotonCoefficients<Lane1>.C3 => 2 * U4;
}
