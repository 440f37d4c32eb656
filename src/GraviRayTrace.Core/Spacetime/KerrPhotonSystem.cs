using System;
using System.Diagnostics.CodeAnalysis;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Spacetime;

/// <summary>
/// The Kerr photon geodesic equations in Mino time (d lambda_M = d tau / Sigma, Mino 2003, PRD 67, 084027),
/// in second-order form so that radial and polar turning points pass without square roots:
/// <code>
///   du/dλ = p_u,        dp_u/dλ = U'(u)/2 = (a² - η - λ²) u + 3 [η + (λ - a)²] u² - 2 a² η u³
///   dχ/dλ = p_χ,        dp_χ/dλ = Θ'(χ)/2 = -a² sin χ cos χ + λ² cos χ / sin³ χ
///   dφ/dλ = a u (2 - a λ u) / (1 - 2u + a² u²) + λ / sin² χ
/// </code>
/// Here u = 1/r (it reaches 0, infinity, in finite Mino time, and R(r) = r^4 U(u) makes the radial
/// motion a quartic polynomial: no loss of precision however far the observer is), and χ is the polar
/// angle measured from the nearer pole (χ = θ in the northern hemisphere, π - θ in the southern),
/// so that angles next to either pole keep full relative precision. The equations are invariant under
/// θ → π - θ, so the tracer mirrors χ at each equator crossing and the same system serves both hemispheres.
/// The φ equation is a/Δ (r² + a² - aλ) + λ/sin²θ - a rewritten with Δ = r² (1 - 2u + a² u²).
/// First integrals: p_u² = U(u) and p_χ² = Θ(χ), which together are the null condition with Carter's constant.
/// </summary>
/// <remarks>
/// <para>State layout: [u, p_u, χ, p_χ, φ] in a fixed-size <see cref="KerrState"/>. One sin/cos pair per
/// evaluation; no allocation. The arithmetic is <see cref="KerrEquations"/>', written once for one ray and for the
/// packet tracer's lanes; one spin reaches it, the photon's (a metric of another spin is refused).</para>
/// <para>Why <see cref="Project"/> matters: near the photon shell a ray's fate and winding depend on its
/// constants through ln(1/ε), ε its distance from the critical curve, so an error δ in the first integral
/// p_u² = U(u) acts like an error δ in the constants and is amplified by about 1/ε (measured: direction
/// error ≈ tolerance / ε without projection). The constants are exact parameters here, so restoring both
/// first integrals after every step leaves only a phase error along the true orbit, which is not amplified.</para>
/// </remarks>
public readonly struct KerrPhotonSystem : IOdeSystem<KerrState>
{
    /// <summary>Index of u = 1/r.</summary>
    public const int U = 0;

    /// <summary>Index of p_u = du/dλ.</summary>
    public const int PU = 1;

    /// <summary>Index of χ, the polar angle from the nearer pole.</summary>
    public const int Chi = 2;

    /// <summary>Index of p_χ = dχ/dλ.</summary>
    public const int PChi = 3;

    /// <summary>Index of φ.</summary>
    public const int Phi = 4;

    /// <summary>The state dimension.</summary>
    public const int StateSize = 5;

    /// <summary>The radial event coordinate u and its momentum p_u (its derivative in Mino time).</summary>
    public static readonly EventCoordinate Radial = new(U, PU);

    /// <summary>The polar event coordinate χ and its momentum p_χ.</summary>
    public static readonly EventCoordinate Polar = new(Chi, PChi);

    private readonly PhotonCoefficients _coefficients;
    private readonly double _polarMomentumBound;

    /// <summary>Creates the system for one photon.</summary>
    /// <param name="constants">The photon's constants of motion.</param>
    public KerrPhotonSystem(in PhotonConstants constants)
    {
        Constants = constants;
        _coefficients = new PhotonCoefficients(constants);
        _polarMomentumBound = constants.PolarMomentumBound;
    }

    /// <summary>Creates the system for one photon in a metric made once per frame.</summary>
    /// <param name="constants">The photon's constants of motion.</param>
    /// <param name="metric">The metric: of the photon's own spin (one spin reaches the equations, the photon's).</param>
    /// <exception cref="ArgumentException">The metric's spin is not the photon's.</exception>
    public KerrPhotonSystem(in PhotonConstants constants, in KerrMetric metric)
        : this(constants)
    {
        CheckSpin(constants, metric);
    }

    /// <summary>Gets the constants of motion.</summary>
    public PhotonConstants Constants { get; }

    /// <inheritdoc />
    public static int Dimension => StateSize;

    /// <summary>Gets the components the equations read: u, p_u, χ and p_χ; φ is an output only (as the packets take it).</summary>
    public static int Inputs => Phi;

    /// <summary>Throws unless a photon and a metric have one spin (the same bits: a² and Δ then agree exactly).</summary>
    /// <param name="constants">The photon's constants.</param>
    /// <param name="metric">The metric.</param>
    /// <exception cref="ArgumentException">The spins differ.</exception>
    public static void CheckSpin(in PhotonConstants constants, in KerrMetric metric)
    {
        if (BitConverter.DoubleToInt64Bits(constants.Spin) != BitConverter.DoubleToInt64Bits(metric.Spin))
        {
            ThrowSpin(constants.Spin, metric.Spin);
        }
    }

    [DoesNotReturn]
    [MethodImpl(MethodImplOptions.NoInlining)]
    private static void ThrowSpin(double ray, double metric) =>
        throw new ArgumentException($"the ray's spin {ray:R} is not the metric's {metric:R}", nameof(metric));

    /// <inheritdoc />
    /// <remarks>
    /// A call of its own, not inlined: inlined six times into a Cash-Karp step, the shared arithmetic's lane
    /// operations used up the JIT's inlining budget and became calls (the scalar tracer ran at half its speed).
    /// </remarks>
    [MethodImpl(MethodImplOptions.NoInlining)]
    public void Evaluate(in KerrState y, ref KerrState dydt)
    {
        Lane1 u = y[U], chi = y[Chi];
        KerrEquations.Derivatives(_coefficients, u, chi, out Lane1 dpu, out Lane1 dpChi, out Lane1 dphi);
        dydt[U] = y[PU];
        dydt[PU] = dpu.Value;
        dydt[Chi] = y[PChi];
        dydt[PChi] = dpChi.Value;
        dydt[Phi] = dphi.Value;
    }

    /// <summary>
    /// The threshold of p_χ in the error norm is the bound of |p_χ| along the whole ray, <see cref="PhotonConstants.PolarMomentumBound"/>;
    /// every other component has none.
    /// </summary>
    /// <remarks>
    /// p_χ swings between +-sqrt(Θ) and passes through 0 at every polar turning point, where a relative scale of |p_χ|
    /// alone held its error up to that bound times tighter than anywhere else on the ray (the tolerance becomes
    /// absolute), for the same error in where the ray lands: near the turn the polar motion's phase moves by the
    /// error in p_χ over |Θ'/2|, which is largest there. Judged against the bound, p_χ is held to the same fraction of
    /// its swing all the way; measured with <c>bench accuracy</c> (README, "What accuracy costs").
    /// </remarks>
    /// <param name="index">The component.</param>
    /// <returns>The bound for p_χ, else 0.</returns>
    public double Threshold(int index) => index == PChi ? _polarMomentumBound : 0;

    /// <summary>
    /// Restores p_u² = U(u) and p_χ² = Θ(χ) by one Gauss-Newton step each along the gradient of the
    /// constraint g: (x, p) -= g ∇g / |∇g|², with ∇g = (-U'(u), 2 p_u) and (-Θ'(χ), 2 p_χ). The step is of
    /// the size of the local error, so it keeps the integrator's order; it reduces g to O(g²).
    /// (<see cref="KerrEquations.Project{T, TC}"/>, the packets' too.)
    /// </summary>
    /// <param name="y">The state.</param>
    /// <returns>max(|p_u² - U(u)|, |p_χ² - Θ(χ)|) before the correction.</returns>
    public double Project(ref KerrState y)
    {
        Lane1 u = y[U], pu = y[PU], chi = y[Chi], pChi = y[PChi];
        KerrEquations.Project(_coefficients, ref u, ref pu, ref chi, ref pChi, out Lane1 projection);
        y[U] = u.Value;
        y[PU] = pu.Value;
        y[Chi] = chi.Value;
        y[PChi] = pChi.Value;
        return projection.Value;
    }
}

/// <summary>The state [u, p_u, χ, p_χ, φ] of <see cref="KerrPhotonSystem"/>: five doubles, no bounds checks at constant indices.</summary>
[InlineArray(KerrPhotonSystem.StateSize)]
public struct KerrState
{
    private double _element0;
}

/// <summary>A state coordinate that events are located on, and the momentum that is its derivative in Mino time.</summary>
/// <param name="Coordinate">The index of the coordinate (u or χ).</param>
/// <param name="Momentum">The index of its momentum (p_u or p_χ), the event function's slope for Newton's method.</param>
public readonly record struct EventCoordinate(int Coordinate, int Momentum);
