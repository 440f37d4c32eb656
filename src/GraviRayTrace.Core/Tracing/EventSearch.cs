using System;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Locate's safeguarded Newton search for the step length t in [0, hTaken] at which an event coordinate g meets its
/// target, as a state between steps: the scalar tracer runs it in a loop, a packet lane one step per packet step.
/// </summary>
/// <remarks>
/// <para>The start is the root of the cubic Hermite interpolant of g over the trial step: g and its derivative
/// (the coordinate's momentum, p_u for u and p_χ for χ) are known at both ends for free, and the cubic is
/// fourth-order accurate where the secant is second-order, so Newton (each iterate a full Cash-Karp step) usually
/// needs one or two steps instead of four.</para>
/// <para>The search ends when Newton's correction is below <see cref="ResolutionPerTolerance"/> times the
/// tolerance times the trial step (or below the resolution of t, which rules at tight tolerances), and the event
/// is the last step taken: its state is in the proposal, so it is committed as it stands (where Newton's correction
/// is small enough, <see cref="RayTracer.EulerFinish"/> takes it as an Euler step instead of a further Cash-Karp step). The
/// error that leaves in the state is the correction times the state's rate, a thousandth of what the step itself
/// may err by; the event handlers set or reflect the located component exactly, so they need no particular side of
/// the root.</para>
/// <para>Invariant: g has the sign of gLo at lo and the other sign at hi (the bracket from the trial step).</para>
/// </remarks>
internal struct EventSearch
{
    /// <summary>How fine the located time is, per unit tolerance and per unit trial step.</summary>
    public const double ResolutionPerTolerance = 1e-3;

    private double _lo;
    private double _hi;
    private double _gLo;
    private double _t;
    private double _resolution;
    private int _iteration;

    /// <summary>Gets the step the search tries next (after a <see cref="Begin"/> or <see cref="Next"/> that returned false).</summary>
    public readonly double T => _t;

    /// <summary>Gets a value indicating whether the last <see cref="Next"/> that returned false took Newton's step (not a bisection).</summary>
    public bool Newton { readonly get; private set; }

    /// <summary>Starts the search from the trial step's two ends.</summary>
    /// <param name="gLo">Coordinate minus target at the committed state.</param>
    /// <param name="gHi">Coordinate minus target at the trial step's end.</param>
    /// <param name="slopeLo">The coordinate's momentum at the committed state.</param>
    /// <param name="slopeHi">The coordinate's momentum at the trial step's end.</param>
    /// <param name="hTaken">The trial step.</param>
    /// <param name="tolerance">The integrator's tolerance.</param>
    /// <param name="t">0 if it returns true (the event is at the committed state), else the first step to try.</param>
    /// <returns>Whether the event is located already (at the committed state itself).</returns>
    public bool Begin(double gLo, double gHi, double slopeLo, double slopeHi, double hTaken, double tolerance, out double t)
    {
        _lo = 0;
        _hi = hTaken;
        _gLo = gLo;
        _iteration = 0;
        _resolution = ResolutionPerTolerance * tolerance * hTaken;
        if (gLo == 0)
        {
            t = 0;
            return true;
        }

        _t = t = gLo == gHi ? _hi : HermiteRoot(gLo, gHi, slopeLo * hTaken, slopeHi * hTaken, gLo / (gLo - gHi)) * hTaken;
        return false;
    }

    /// <summary>One iteration after the step to the last t: bracket, Newton, convergence (at most 40 steps).</summary>
    /// <param name="g">Coordinate minus target after the step.</param>
    /// <param name="slope">The coordinate's momentum there (its derivative in Mino time).</param>
    /// <param name="t">The located time (that of the step just taken) if it returns true, else the next step to try.</param>
    /// <returns>Whether the event is located.</returns>
    public bool Next(double g, double slope, out double t)
    {
        t = _t;
        if (g == 0)
        {
            return true;
        }

        if ((g > 0) == (_gLo > 0))
        {
            _lo = t;
            _gLo = g;
        }
        else
        {
            _hi = t;
        }

        double next = t - (g / slope);
        Newton = next > _lo && next < _hi;
        if (!Newton)
        {
            next = 0.5 * (_lo + _hi);
        }

        double correction = Math.Abs(next - _t);
        if (correction <= _resolution || correction <= 4 * double.Epsilon + (2e-16 * Math.Abs(_t)) || _hi - _lo <= 2e-16 * _hi || ++_iteration >= 40)
        {
            return true;
        }

        _t = next;
        t = next;
        return false;
    }

    /// <summary>
    /// The root in (0, 1) of the cubic through g(0) = g0, g(1) = g1 with slopes m0 and m1 (per unit s): three Newton
    /// steps from the secant's root, which it returns if the cubic's root is not inside or the steps fail.
    /// </summary>
    private static double HermiteRoot(double g0, double g1, double m0, double m1, double secant)
    {
        double delta = g1 - g0;
        double c2 = (3 * delta) - (2 * m0) - m1;
        double c3 = m0 + m1 - (2 * delta);
        double s = secant;
        for (int i = 0; i < 3; i++)
        {
            double value = g0 + (s * (m0 + (s * (c2 + (s * c3)))));
            double slope = m0 + (s * ((2 * c2) + (3 * s * c3)));
            s -= value / slope;
        }

        return s > 0 && s < 1 ? s : secant;
    }
}
