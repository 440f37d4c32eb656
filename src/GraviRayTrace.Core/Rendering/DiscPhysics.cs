using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Rendering;

/// <summary>
/// A thin disc of gas on circular Keplerian equatorial orbits: the frequency shift between a disc element and
/// the camera, and the Novikov-Thorne temperature profile.
/// </summary>
/// <remarks>
/// <para>Orbits: Omega = s / (r^(3/2) + s a) with s = +1 for orbits toward +phi (Bardeen, Press and Teukolsky 1972,
/// eq. 2.16); the disc co-rotates with the hole (s = sign a) unless counter-rotating.</para>
/// <para>Shift: g = nu_camera / nu_emitter = E_camera / (u^t (E - Omega L)), with E and L the photon's conserved
/// energy and angular momentum and E_camera its energy in the camera's frame; u^t = 1/sqrt(-(g_tt + 2 Omega g_tphi
/// + Omega^2 g_phiphi)) on the equator. For a Schwarzschild emitter at r seen from far away on the axis (L = 0),
/// g = sqrt(1 - 3/r).</para>
/// <para>Temperature: T ~ F^(1/4) with the Page and Thorne (1974, ApJ 191, 499, eq. 15n) flux
/// F(r) ~ f(x) / (x^4 (x^3 - 3x + 2a)), x = sqrt(r), zero at the ISCO, in units where T peaks at the scene's DiscTemperature.</para>
/// </remarks>
public sealed class DiscPhysics
{
    private readonly KerrMetric _metric;
    private readonly double _sense;
    private readonly double _inner;
    private readonly double _x0;
    private readonly double _x1;
    private readonly double _x2;
    private readonly double _x3;
    private readonly double _peakFlux;

    /// <summary>Creates the disc model.</summary>
    /// <param name="spin">a.</param>
    /// <param name="counterRotating">True for a disc orbiting against the hole.</param>
    public DiscPhysics(double spin, bool counterRotating)
        : this(new KerrMetric(spin), counterRotating)
    {
    }

    /// <summary>Creates the disc model in a metric made once per frame.</summary>
    /// <param name="metric">The metric.</param>
    /// <param name="counterRotating">True for a disc orbiting against the hole.</param>
    public DiscPhysics(in KerrMetric metric, bool counterRotating)
    {
        _metric = metric;
        double spin = metric.Spin;
        double coSense = spin < 0 ? -1 : 1;
        _sense = counterRotating ? -coSense : coSense;

        // In the orbit's own sense the spin is s a: positive for co-rotation.
        double aOrbit = _sense * spin;
        _inner = metric.Isco(prograde: !counterRotating);
        _x0 = Math.Sqrt(_inner);

        // Roots of x^3 - 3x + 2 aOrbit = 0 (Page and Thorne 1974). The cubic has its local maximum 2 + 2a >= 0 at
        // x = -1 and minimum 2a - 2 <= 0 at x = 1, so the roots lie in [1, 2], [-1, 1] and [-2, -1]: bisection
        // finds each to the last bit with basic operations only (deterministic, unlike acos/cos).
        _x1 = CubicRoot(aOrbit, 1, 2);
        _x2 = CubicRoot(aOrbit, -1, 1);
        _x3 = CubicRoot(aOrbit, -2, -1);
        AOrbit = aOrbit;
        _peakFlux = 0;
        for (double r = _inner; r < 60 * _inner; r *= 1.0005)
        {
            _peakFlux = Math.Max(_peakFlux, Flux(r));
        }
    }

    /// <summary>Gets the spin as seen by the disc's orbits (positive when they co-rotate).</summary>
    public double AOrbit { get; }

    /// <summary>Gets the ISCO of the disc's sense of rotation.</summary>
    public double Isco => _inner;

    /// <summary>Angular velocity d phi / dt of the circular orbit at r (signed).</summary>
    /// <param name="r">Radius.</param>
    /// <returns>Omega.</returns>
    public double AngularVelocity(double r) => _metric.OrbitalAngularVelocity(r, _sense);

    /// <summary>u^t of the circular orbit at r; NaN where no timelike circular orbit exists.</summary>
    /// <param name="r">Radius.</param>
    /// <returns>dt/dtau.</returns>
    public double TimeComponent(double r) => _metric.OrbitalTimeComponent(r, _sense);

    /// <summary>g = E_camera / (u^t (E - Omega L)) for a photon of energy E and angular momentum L.</summary>
    /// <param name="r">Emitter radius.</param>
    /// <param name="energy">The photon's conserved E, in units where its energy in the camera frame is 1.</param>
    /// <param name="angularMomentum">The photon's conserved L, same units.</param>
    /// <returns>g, or 0 where no circular orbit exists (inside the photon orbit).</returns>
    public double Shift(double r, double energy, double angularMomentum)
    {
        double ut = TimeComponent(r);
        if (!double.IsFinite(ut))
        {
            return 0;
        }

        return 1 / (ut * (energy - (AngularVelocity(r) * angularMomentum)));
    }

    /// <summary>Temperature at r relative to the disc's hottest ring (0 inside the ISCO).</summary>
    /// <param name="r">Radius.</param>
    /// <returns>T / T_max in [0, 1].</returns>
    public double RelativeTemperature(double r) => r <= _inner ? 0 : Math.Sqrt(Math.Sqrt(Math.Max(0, Flux(r)) / _peakFlux));

    /// <summary>The Page-Thorne flux shape (arbitrary scale).</summary>
    /// <param name="r">Radius outside the ISCO.</param>
    /// <returns>F(r) up to a constant.</returns>
    public double Flux(double r)
    {
        double x = Math.Sqrt(r), a = AOrbit;
        double bracket = x - _x0 - (1.5 * a * DetMath.Log(x / _x0))
            - (Term(_x1, _x2, _x3) * DetMath.Log((x - _x1) / (_x0 - _x1)))
            - (Term(_x2, _x1, _x3) * DetMath.Log((x - _x2) / (_x0 - _x2)))
            - (Term(_x3, _x1, _x2) * DetMath.Log((x - _x3) / (_x0 - _x3)));
        return bracket / (x * x * x * x * ((x * x * x) - (3 * x) + (2 * a)));

        double Term(double xi, double xj, double xk) => 3 * (xi - a) * (xi - a) / (xi * (xi - xj) * (xi - xk));
    }

    private static double CubicRoot(double a, double lo, double hi)
    {
        double fLo = (lo * lo * lo) - (3 * lo) + (2 * a);
        for (int i = 0; i < 200; i++)
        {
            double mid = 0.5 * (lo + hi);
            if (mid == lo || mid == hi)
            {
                break;
            }

            double fMid = (mid * mid * mid) - (3 * mid) + (2 * a);
            if ((fMid > 0) == (fLo > 0))
            {
                lo = mid;
                fLo = fMid;
            }
            else
            {
                hi = mid;
            }
        }

        return 0.5 * (lo + hi);
    }
}
