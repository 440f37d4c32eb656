using System;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Spacetime;

/// <summary>
/// The Kerr metric of one spin in Boyer-Lindquist coordinates (G = c = M = 1), with the quantities the camera, the
/// disc and the photon equations share, written once with the paper's symbols:
/// <code>
///   Σ = r² + a² cos²θ,    Δ = r² - 2r + a²,    A = (r² + a²)² - a² Δ sin²θ,
///   ω = 2 a r / A  (the frame-dragging rate, dφ/dt of the ZAMO),    lapse α = sqrt(Σ Δ / A),
///   on the equator:  g_tt = -(1 - 2/r),  g_tφ = -2a/r,  g_φφ = r² + a² + 2a²/r,
///   circular orbits: Ω = s / (r^(3/2) + s a),  s = ±1 the sense of the orbit,
/// </code>
/// (Bardeen, Press and Teukolsky 1972, ApJ 178, 347, eqs. 2.1, 2.16 and 3.2). The horizon r+ and both ISCOs are
/// computed once, when the metric is made: make one per frame, not per ray.
/// </summary>
public readonly struct KerrMetric
{
    /// <summary>Creates the metric of a spin.</summary>
    /// <param name="spin">a, with |a| &lt; 1 (see <see cref="Kerr.ValidateSpin"/>).</param>
    public KerrMetric(double spin)
    {
        Spin = spin;
        A2 = spin * spin;
        OuterHorizon = Kerr.OuterHorizon(spin);
        IscoPrograde = Kerr.Isco(spin, prograde: true);
        IscoRetrograde = Kerr.Isco(spin, prograde: false);
    }

    /// <summary>Gets the spin a.</summary>
    public double Spin { get; }

    /// <summary>Gets a².</summary>
    public double A2 { get; }

    /// <summary>Gets the outer horizon r+ = 1 + sqrt(1 - a²).</summary>
    public double OuterHorizon { get; }

    /// <summary>Gets the ISCO of orbits co-rotating with the hole.</summary>
    public double IscoPrograde { get; }

    /// <summary>Gets the ISCO of orbits counter-rotating with the hole.</summary>
    public double IscoRetrograde { get; }

    /// <summary>The ISCO of one sense of rotation.</summary>
    /// <param name="prograde">True for co-rotating orbits.</param>
    /// <returns>Its radius.</returns>
    public double Isco(bool prograde) => prograde ? IscoPrograde : IscoRetrograde;

    /// <summary>Σ = r² + a² cos²θ.</summary>
    /// <param name="r">Radius.</param>
    /// <param name="cos">cos θ.</param>
    /// <returns>Σ.</returns>
    public double Sigma(double r, double cos) => (r * r) + (A2 * cos * cos);

    /// <summary>Δ = r² - 2r + a²: zero on the horizons.</summary>
    /// <param name="r">Radius.</param>
    /// <returns>Δ.</returns>
    public double Delta(double r) => (r * r) - (2 * r) + A2;

    /// <summary>Δ / r² = 1 - 2u + a² u², with u = 1/r (finite at infinity).</summary>
    /// <param name="u">1/r.</param>
    /// <returns>Δ / r².</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public double DeltaOverR2(double u) => KerrEquations.DeltaOverR2<Lane1>(A2, u).Value;

    /// <summary>A = (r² + a²)² - a² Δ sin²θ.</summary>
    /// <param name="r">Radius.</param>
    /// <param name="sin">sin θ.</param>
    /// <returns>A.</returns>
    public double BigA(double r, double sin)
    {
        double r2a2 = (r * r) + A2;
        return (r2a2 * r2a2) - (A2 * Delta(r) * sin * sin);
    }

    /// <summary>The frame of the zero-angular-momentum observer at (r, θ).</summary>
    /// <param name="r">Radius, outside the horizon.</param>
    /// <param name="sin">sin θ.</param>
    /// <param name="cos">cos θ.</param>
    /// <returns>The frame's metric quantities.</returns>
    public ZamoFrame Zamo(double r, double sin, double cos)
    {
        double sigma = Sigma(r, cos);
        double delta = Delta(r);
        double bigA = BigA(r, sin);
        return new ZamoFrame(sigma, delta, bigA, 2 * Spin * r / bigA, Math.Sqrt(sigma * delta / bigA), Math.Sqrt(bigA / sigma) * sin);
    }

    /// <summary>The equatorial metric components (θ = π/2) at r.</summary>
    /// <param name="r">Radius.</param>
    /// <returns>(g_tt, g_tφ, g_φφ).</returns>
    public (double Gtt, double Gtphi, double Gphiphi) Equatorial(double r) =>
        (-(1 - (2 / r)), -2 * Spin / r, (r * r) + A2 + (2 * A2 / r));

    /// <summary>Angular velocity dφ/dt of the circular equatorial orbit at r.</summary>
    /// <param name="r">Radius.</param>
    /// <param name="sense">+1 for an orbit toward +φ, -1 toward -φ.</param>
    /// <returns>Ω (signed).</returns>
    public double OrbitalAngularVelocity(double r, double sense) => sense / ((r * Math.Sqrt(r)) + (sense * Spin));

    /// <summary>u^t = dt/dτ of the circular equatorial orbit at r; NaN where no timelike circular orbit exists.</summary>
    /// <param name="r">Radius.</param>
    /// <param name="sense">+1 for an orbit toward +φ, -1 toward -φ.</param>
    /// <returns>u^t.</returns>
    public double OrbitalTimeComponent(double r, double sense)
    {
        double omega = OrbitalAngularVelocity(r, sense);
        (double gtt, double gtphi, double gphiphi) = Equatorial(r);
        double norm = -(gtt + (2 * omega * gtphi) + (omega * omega * gphiphi));
        return norm > 0 ? 1 / Math.Sqrt(norm) : double.NaN;
    }
}

/// <summary>The metric quantities of the ZAMO's frame at one point (Bardeen, Press and Teukolsky 1972, eq. 3.2).</summary>
/// <param name="Sigma">Σ.</param>
/// <param name="Delta">Δ.</param>
/// <param name="BigA">A.</param>
/// <param name="Omega">ω = 2ar/A, the ZAMO's angular velocity.</param>
/// <param name="Lapse">sqrt(ΣΔ/A): the ZAMO's dτ/dt.</param>
/// <param name="AzimuthalRadius">sqrt(A/Σ) sin θ = sqrt(g_φφ): the ZAMO's circumferential radius.</param>
public readonly record struct ZamoFrame(double Sigma, double Delta, double BigA, double Omega, double Lapse, double AzimuthalRadius);
