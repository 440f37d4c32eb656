using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>The aim: a trial step that would reach infinity or the equator, aimed just past it.</summary>
public static partial class RayTracer
{
    /// <summary>
    /// How far off, per unit step, the Taylor root of <see cref="AimAt"/> may be estimated to lie and still be aimed at:
    /// beyond it the aimed trial would mostly end out of the Euler step's reach, and the search's step would be needed
    /// after all.
    /// </summary>
    private const double AimReach = 1e-3;

    /// <summary>
    /// How many trial steps ahead the linear estimate of the time to an event may put it for <see cref="Aim"/> to look
    /// closer (a cheap first test: the Taylor root is rarely inside the trial when the linear one is this far past it).
    /// </summary>
    internal const double AimWindow = 1.25;

    /// <summary>
    /// The trial step aimed just past the escape or the equator crossing the ray would reach within the trial (the
    /// nearer, where both: <see cref="EscapeAim"/>, <see cref="CrossingAim"/>), or infinity (not aimed).
    /// </summary>
    /// <param name="u">u at the committed state.</param>
    /// <param name="pu">p_u there.</param>
    /// <param name="dpu">dp_u/dλ there.</param>
    /// <param name="chi">χ there.</param>
    /// <param name="pChi">p_χ there.</param>
    /// <param name="dpChi">dp_χ/dλ there.</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="equatorial">Whether the ray stays in the equatorial plane (it never crosses it).</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <param name="aimedAt">The event aimed at (<see cref="EventKind.None"/> when not aimed).</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    internal static double Aim(double u, double pu, double dpu, double chi, double pChi, double dpChi, in PhotonConstants c, bool equatorial, double hTry, out EventKind aimedAt)
    {
        double escape = EscapeAim(u, pu, dpu, c, hTry);
        double crossing = equatorial ? double.PositiveInfinity : CrossingAim(chi, pChi, dpChi, c, hTry);
        aimedAt = crossing < escape ? EventKind.Equator : escape < double.PositiveInfinity ? EventKind.Escape : EventKind.None;
        return Math.Min(escape, crossing);
    }

    /// <summary>
    /// A trial step aimed just past infinity, where the ray would reach it within the trial (see <see cref="AimAt"/>):
    /// near infinity u'' = U'(u)/2 = u (U2 + 1.5 U3 u + 2 U4 u²) vanishes with u, so u is nearly linear in Mino time.
    /// </summary>
    /// <remarks>
    /// Only an outgoing ray whose linear estimate of the time to infinity, u / -p_u, is below <see cref="AimWindow"/> trials is
    /// considered (a test the packet makes on whole packets, with the same operations).
    /// </remarks>
    /// <param name="u">u at the committed state.</param>
    /// <param name="pu">p_u there (u').</param>
    /// <param name="dpu">dp_u/dλ there (u'', the derivative's component).</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    internal static double EscapeAim(double u, double pu, double dpu, in PhotonConstants c, double hTry)
    {
        if (!(u > 0 && pu < 0 && u + (AimWindow * hTry * pu) < 0))
        {
            return double.PositiveInfinity;
        }

        // u'' = g(u) = c1 u + c2 u² + c3 u³ (KerrPhotonSystem's dp_u), and u''' to u^(5) by the chain rule from g',
        // g'' and g''' = 6 c3.
        double c1 = c.U2, c2 = 1.5 * c.U3, c3 = 2 * c.U4;
        double slope = c1 + (u * ((2 * c2) + (3 * c3 * u)));
        double curve = (2 * c2) + (6 * c3 * u);
        double d3u = pu * slope;
        double d4u = (dpu * slope) + (pu * pu * curve);
        double d5u = (6 * c3 * pu * pu * pu) + (3 * curve * pu * dpu) + (slope * d3u);
        return AimAt(u, pu, dpu, d3u, d4u, d5u, hTry);
    }

    /// <summary>
    /// A trial step aimed just past the equator, where the ray would cross it within the trial (see <see cref="AimAt"/>):
    /// there χ'' = F(χ) = -a² sin χ cos χ + λ² cos χ / sin³ χ (the polar force, <see cref="PhotonConstants.PolarForce"/>)
    /// vanishes with cos χ, so χ is nearly linear in Mino time. F', F'' and F''' are its derivatives in χ:
    /// -a² (c² - s²) - λ² (s² + 3c²) / s⁴, 4a² s c + 4λ² c (2s² + 3c²) / s⁵ and 4a² (c² - s²) - 4λ² (2s⁴ + 15 s² c² + 15 c⁴) / s⁶.
    /// </summary>
    /// <remarks>
    /// Only a ray moving toward the equator (χ measured from the nearer pole, so p_χ &gt; 0) whose linear estimate of the
    /// time to it, (π/2 - χ) / p_χ, is below <see cref="AimWindow"/> trials is considered (a test the packet makes on whole packets).
    /// </remarks>
    /// <param name="chi">χ at the committed state.</param>
    /// <param name="pChi">p_χ there (χ').</param>
    /// <param name="dpChi">dp_χ/dλ there (χ'' = F(χ), the derivative's component).</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    internal static double CrossingAim(double chi, double pChi, double dpChi, in PhotonConstants c, double hTry)
    {
        double psi = chi - HalfPi;
        if (!(pChi > 0 && psi < 0 && psi + (AimWindow * hTry * pChi) > 0))
        {
            return double.PositiveInfinity;
        }

        (double sin, double cos) = DetMath.SinCos(chi);
        double s2 = sin * sin, c2 = cos * cos;
        double f1 = -c.A2 * (c2 - s2), f2 = 4 * c.A2 * sin * cos, f3 = 4 * c.A2 * (c2 - s2);
        if (c.Lambda2 != 0)
        {
            // As the polar force: the λ² terms are exactly 0 for λ = 0 (finite at the pole).
            double inverseS2 = 1 / s2, inverseS4 = inverseS2 * inverseS2;
            f1 -= c.Lambda2 * (s2 + (3 * c2)) * inverseS4;
            f2 += 4 * c.Lambda2 * cos * ((2 * s2) + (3 * c2)) * inverseS4 / sin;
            f3 -= 4 * c.Lambda2 * ((2 * s2 * s2) + (15 * s2 * c2) + (15 * c2 * c2)) * inverseS4 * inverseS2;
        }

        double d3 = f1 * pChi;
        double d4 = (f2 * pChi * pChi) + (f1 * dpChi);
        double d5 = (f3 * pChi * pChi * pChi) + (3 * f2 * pChi * dpChi) + (f1 * d3);
        return AimAt(psi, pChi, dpChi, d3, d4, d5, hTry);
    }

    /// <summary>
    /// The step at which an event coordinate's Taylor polynomial to fourth order meets its target, plus twice its
    /// estimated error (the fifth-order term and Newton's) so that the trial ends past it; else infinity (not aimed).
    /// </summary>
    /// <remarks>
    /// <para>Where the coordinate is nearly linear in Mino time (u near infinity, χ near the equator), its Taylor root is
    /// close: the trial then ends within reach of <see cref="AimedEvent"/>'s Euler step back to the event, and the event
    /// costs that one evaluation instead of a search's Cash-Karp step and an Euler step. An aim that falls short (the
    /// trial ends before the event) costs a step to it; one whose Euler step is too far takes the search as before:
    /// either way no event is located less closely.</para>
    /// <para>The root: the series reversion in powers of the linear root x = -g / g' (r_k = q_k / g', r2 x about a
    /// hundredth), then one Newton step, whose error is about r2 times its correction squared. Two divisions: this runs
    /// a few times a ray. The scalar tracer and a packet lane call it with the same numbers, so both aim alike.</para>
    /// </remarks>
    /// <param name="g">The coordinate minus its target, at the committed state.</param>
    /// <param name="d1">Its first derivative in Mino time (the momentum).</param>
    /// <param name="d2">Its second.</param>
    /// <param name="d3">Its third.</param>
    /// <param name="d4">Its fourth.</param>
    /// <param name="d5">Its fifth (for the error only).</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    private static double AimAt(double g, double d1, double d2, double d3, double d4, double d5, double hTry)
    {
        double inverse = 1 / d1;
        double q2 = 0.5 * d2, q3 = d3 * (1.0 / 6), q4 = d4 * (1.0 / 24);
        double x = -g * inverse, r2 = q2 * inverse, r3 = q3 * inverse, r4 = q4 * inverse;
        double r22 = r2 * r2;
        double t = x * (1 + (x * (-r2 + (x * (((2 * r22) - r3) + (x * ((5 * r2 * r3) - r4 - (5 * r22 * r2))))))));
        double value = g + (t * (d1 + (t * (q2 + (t * (q3 + (t * q4)))))));
        double rate = d1 + (t * ((2 * q2) + (t * ((3 * q3) + (t * 4 * q4)))));
        double correction = value / rate;
        t -= correction;

        // The fifth-order Taylor term, as an error in the time (over the coordinate's rate), and Newton's (twice its
        // estimate).
        double t2 = t * t;
        double error = (Math.Abs(d5) * (1.0 / 120) * t2 * t2 * t * Math.Abs(inverse)) + (2 * Math.Abs(r2) * correction * correction);
        if (!(t > 0) || !(error <= AimReach * t))
        {
            return double.PositiveInfinity;
        }

        double aim = t + (2 * error) + (1e-12 * t);
        return aim < hTry ? aim : double.PositiveInfinity;
    }
}
