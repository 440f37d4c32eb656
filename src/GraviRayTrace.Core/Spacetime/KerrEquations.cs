using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Spacetime;

/// <summary>
/// The coefficients of <see cref="KerrEquations"/> for one ray (<see cref="Lane1"/>) or a packet of rays, as
/// <see cref="KerrPhotonSystem"/> derives them from <see cref="PhotonConstants"/>. A packet's implementation is a view
/// that loads each where it is used; so the interface allows ref structs.
/// </summary>
/// <typeparam name="T">The lanes.</typeparam>
internal interface IPhotonCoefficients<T>
    where T : struct, ILanes<T>
{
    /// <summary>Gets the spin a (of the ray and of the metric: <see cref="KerrPhotonSystem"/> makes them one).</summary>
    T A { get; }

    /// <summary>Gets a².</summary>
    T A2 { get; }

    /// <summary>Gets lambda = L/E.</summary>
    T Lambda { get; }

    /// <summary>Gets a lambda.</summary>
    T ALambda { get; }

    /// <summary>Gets lambda².</summary>
    T Lambda2 { get; }

    /// <summary>Gets eta = Q/E².</summary>
    T Eta { get; }

    /// <summary>Gets the u² coefficient of U(u).</summary>
    T U2 { get; }

    /// <summary>Gets the u³ coefficient of U(u).</summary>
    T U3 { get; }

    /// <summary>Gets the u⁴ coefficient of U(u).</summary>
    T U4 { get; }

    /// <summary>Gets U2, the u coefficient of U'(u)/2.</summary>
    T C1 { get; }

    /// <summary>Gets 1.5 U3, the u² coefficient of U'(u)/2.</summary>
    T C2 { get; }

    /// <summary>Gets 2 U4, the u³ coefficient of U'(u)/2.</summary>
    T C3 { get; }
}

/// <summary>The coefficients of one ray, derived once (in the system's constructor), read as one lane.</summary>
internal readonly struct PhotonCoefficients : IPhotonCoefficients<Lane1>
{
    private readonly double _a;
    private readonly double _a2;
    private readonly double _lambda;
    private readonly double _aLambda;
    private readonly double _lambda2;
    private readonly double _eta;
    private readonly double _u2;
    private readonly double _u3;
    private readonly double _u4;
    private readonly double _c2;
    private readonly double _c3;

    /// <summary>Reads a ray's coefficients once, as <see cref="PhotonConstants"/> derives them, for the many evaluations of its ray.</summary>
    /// <param name="c">Its constants.</param>
    public PhotonCoefficients(in PhotonConstants c)
        : this(Read<PhotonConstants>(c))
    {
    }

    private PhotonCoefficients((double A, double A2, double Lambda, double ALambda, double Lambda2, double Eta, double U2, double U3, double U4, double C2, double C3) k)
    {
        (_a, _a2, _lambda, _aLambda, _lambda2, _eta, _u2, _u3, _u4, _c2, _c3) = k;
    }

    public Lane1 A => _a;

    public Lane1 A2 => _a2;

    public Lane1 Lambda => _lambda;

    public Lane1 ALambda => _aLambda;

    public Lane1 Lambda2 => _lambda2;

    public Lane1 Eta => _eta;

    public Lane1 U2 => _u2;

    public Lane1 U3 => _u3;

    public Lane1 U4 => _u4;

    public Lane1 C1 => _u2;

    public Lane1 C2 => _c2;

    public Lane1 C3 => _c3;

    private static (double, double, double, double, double, double, double, double, double, double, double) Read<TC>(in TC c)
        where TC : IPhotonCoefficients<Lane1> =>
        (c.A.Value, c.A2.Value, c.Lambda.Value, c.ALambda.Value, c.Lambda2.Value, c.Eta.Value, c.U2.Value, c.U3.Value, c.U4.Value, c.C2.Value, c.C3.Value);
}

/// <summary>
/// The Kerr photon equations of <see cref="KerrPhotonSystem"/> (Mino time, u = 1/r, χ from the nearer pole), written
/// once for every width: the scalar system calls them on one lane (<see cref="Lane1"/>), the packet tracer on sixteen.
/// So the two give the same bits by construction, with the same operations in the same order (no fused multiply-add).
/// </summary>
/// <remarks>
/// <code>
///   dp_u/dλ = U'(u)/2 = u (c1 + u (c2 + u c3)),   U(u) = 1 + u² (U2 + u (U3 + u U4)),
///   dp_χ/dλ = Θ'(χ)/2 = -a² sin χ cos χ + λ² cos χ / sin³ χ,   Θ(χ) = η + a² cos² χ - λ² cos² χ / sin² χ,
///   dφ/dλ  = a u (2 - a λ u) / (Δ/r²) + λ / sin² χ,   Δ/r² = 1 - 2u + a² u²
/// </code>
/// (Gralla and Lupsasca 2020, PRD 101, 044032, eqs. 8-9, in u = 1/r; Mino 2003). One sine and cosine per evaluation,
/// as GYOTO's KerrBL::diff takes them. Where λ (or λ²) is exactly 0 its term is exactly 0, so rays through the pole
/// stay finite there (0 x infinity would be NaN).
/// </remarks>
internal static class KerrEquations
{
    /// <summary>Δ/r² = 1 - 2u + a² u² (<see cref="KerrMetric.DeltaOverR2"/>).</summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <param name="a2">a².</param>
    /// <param name="u">1/r.</param>
    /// <returns>Δ/r².</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T DeltaOverR2<T>(T a2, T u)
        where T : struct, ILanes<T> => (T.Create(1) - (T.Create(2) * u)) + ((a2 * u) * u);

    /// <summary>
    /// The right-hand side but for du/dλ = p_u and dχ/dλ = p_χ, which the caller has: dp_u/dλ, dp_χ/dλ and dφ/dλ.
    /// </summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="u">u = 1/r.</param>
    /// <param name="chi">χ.</param>
    /// <param name="dpu">dp_u/dλ.</param>
    /// <param name="dpChi">dp_χ/dλ.</param>
    /// <param name="dphi">dφ/dλ.</param>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Derivatives<T, TC>(in TC c, in T u, in T chi, out T dpu, out T dpChi, out T dphi)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct
    {
        // The sine inlined where the JIT's inlining budget holds it with the rest (two registers a lane operation);
        // with four, the evaluation's own lane operations became calls (half the speed), so those call it.
        T sin, cos;
        if (typeof(T) == typeof(Lane1))
        {
            DetMath.SinCosOneLane(chi, out sin, out cos);
        }
        else if (typeof(T) == typeof(Lanes512))
        {
            DetMath.SinCosInline(chi, out sin, out cos);
        }
        else
        {
            DetMath.SinCos(chi, out sin, out cos);
        }

        T inverseSin = T.Create(1) / sin;
        T inverseSin2 = inverseSin * inverseSin;

        // Delta / r^2: zero on the horizons; the tracer stops before the outer one.
        T deltaOverR2 = DeltaOverR2(c.A2, u);
        dpu = u * (c.C1 + (u * (c.C2 + (u * c.C3))));
        dpChi = PolarForce(c, sin, cos, inverseSin, inverseSin2);
        T lambdaTwist = T.Select(T.Equal(c.Lambda, T.Create(0)), T.Create(0), c.Lambda * inverseSin2);
        dphi = (((c.A * u) * (T.Create(2) - (c.ALambda * u))) / deltaOverR2) + lambdaTwist;
    }

    /// <summary>U(u) = 1 + u² (U2 + u (U3 + u U4)).</summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="u">1/r.</param>
    /// <returns>U(u).</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T RadialPotential<T, TC>(in TC c, T u)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct
    {
        T u2 = u * u;
        return T.Create(1) + (u2 * (c.U2 + (u * (c.U3 + (u * c.U4)))));
    }

    /// <summary>U'(u) = u (2 U2 + u (3 U3 + 4 U4 u)).</summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="u">1/r.</param>
    /// <returns>U'(u).</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T RadialPotentialDerivative<T, TC>(in TC c, T u)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct =>
        u * ((T.Create(2) * c.U2) + (u * ((T.Create(3) * c.U3) + ((T.Create(4) * c.U4) * u))));

    /// <summary>Θ(χ) = η + a² cos² χ - λ² cos² χ / sin² χ, from cos χ and 1 / sin² χ.</summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="cos">cos χ.</param>
    /// <param name="inverseSin2">1 / sin² χ.</param>
    /// <returns>Θ.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T PolarPotential<T, TC>(in TC c, T cos, T inverseSin2)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct
    {
        T c2 = cos * cos;
        T lambdaTerm = T.Select(T.Equal(c.Lambda2, T.Create(0)), T.Create(0), (c.Lambda2 * c2) * inverseSin2);
        return (c.Eta + (c.A2 * c2)) - lambdaTerm;
    }

    /// <summary>Θ'(χ)/2 = -a² sin χ cos χ + λ² cos χ / sin³ χ: the polar force of the second-order equations.</summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="sin">sin χ.</param>
    /// <param name="cos">cos χ.</param>
    /// <param name="inverseSin">1 / sin χ.</param>
    /// <param name="inverseSin2">1 / sin² χ.</param>
    /// <returns>Θ'/2.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T PolarForce<T, TC>(in TC c, T sin, T cos, T inverseSin, T inverseSin2)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct
    {
        T lambdaForce = T.Select(T.Equal(c.Lambda2, T.Create(0)), T.Create(0), ((c.Lambda2 * cos) * inverseSin2) * inverseSin);
        return (((-c.A2) * sin) * cos) + lambdaForce;
    }

    /// <summary>
    /// <see cref="KerrPhotonSystem.Project"/>: restores p_u² = U(u) and p_χ² = Θ(χ) by one Gauss-Newton step each along
    /// the constraint's gradient, (x, p) -= g ∇g / |∇g|², ∇g = (-U'(u), 2 p_u) and (-Θ'(χ), 2 p_χ); a lane whose step
    /// would not be finite keeps its values.
    /// </summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <typeparam name="TC">The coefficients.</typeparam>
    /// <param name="c">The coefficients.</param>
    /// <param name="u">u, corrected in place.</param>
    /// <param name="pu">p_u, corrected in place.</param>
    /// <param name="chi">χ, corrected in place.</param>
    /// <param name="pChi">p_χ, corrected in place.</param>
    /// <param name="projection">max(|p_u² - U|, |p_χ² - Θ|) before the correction.</param>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Project<T, TC>(in TC c, ref T u, ref T pu, ref T chi, ref T pChi, out T projection)
        where T : struct, ILanes<T>
        where TC : IPhotonCoefficients<T>, allows ref struct
    {
        T g = (pu * pu) - RadialPotential<T, TC>(c, u);
        T dU = RadialPotentialDerivative<T, TC>(c, u);
        T norm2 = (dU * dU) + ((T.Create(4) * pu) * pu);
        T radial = T.Greater(norm2, T.Create(0)) & IsFinite(g);
        T k = g / norm2;
        T uNew = u + (k * dU);
        T puNew = pu - ((T.Create(2) * k) * pu);
        u = T.Select(radial, uNew, u);
        pu = T.Select(radial, puNew, pu);

        // The sine called in a packet (the projection's own lane work fills the inlining budget), inlined on one lane.
        T sin, cos;
        if (typeof(T) == typeof(Lane1))
        {
            DetMath.SinCosOneLane(chi, out sin, out cos);
        }
        else
        {
            DetMath.SinCos(chi, out sin, out cos);
        }

        T inverseSin = T.Create(1) / sin;
        T inverseSin2 = inverseSin * inverseSin;
        T theta = PolarPotential(c, cos, inverseSin2);
        T dTheta = T.Create(2) * PolarForce(c, sin, cos, inverseSin, inverseSin2);
        T gPolar = (pChi * pChi) - theta;
        T normPolar2 = (dTheta * dTheta) + ((T.Create(4) * pChi) * pChi);
        T polar = T.Greater(normPolar2, T.Create(0)) & IsFinite(gPolar) & IsFinite(normPolar2);
        T kPolar = gPolar / normPolar2;
        T chiNew = chi + (kPolar * dTheta);
        T pChiNew = pChi - ((T.Create(2) * kPolar) * pChi);
        chi = T.Select(polar, chiNew, chi);
        pChi = T.Select(polar, pChiNew, pChi);
        projection = T.Max(T.Abs(g), T.Abs(gPolar));
    }

    /// <summary>The mask of finite lanes (not NaN, not infinite).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static T IsFinite<T>(T x)
        where T : struct, ILanes<T> => T.Less(T.Abs(x), T.Create(double.PositiveInfinity));
}
