using System;
using System.Diagnostics.CodeAnalysis;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Adaptive embedded Runge-Kutta 5(4) integrator with the Cash-Karp coefficients
/// (J. R. Cash and A. H. Karp, ACM TOMS 16 (1990) 201, Table 1; Numerical Recipes 2nd ed. eq. 16.2.6).
/// It knows nothing of the system it integrates: the system is a struct type argument.
/// </summary>
/// <remarks>
/// <para>Usage: <see cref="Reset"/> with the start state, then repeatedly <see cref="TryAdvance"/>, which
/// finds an acceptable step and leaves its result in <see cref="Proposed"/> without committing it; the
/// caller inspects it (events), then calls <see cref="Commit"/>, or <see cref="StepExact"/> with a
/// shorter step (to land on an event) followed by <see cref="Commit"/>.</para>
/// <para>Committed states are projected onto the system's invariants (<see cref="IOdeSystem{TState}.Project"/>);
/// trial states are not, so the error estimate is the method's own.</para>
/// <para>Invariants: <see cref="Derivative"/> always holds f(<see cref="State"/>), so a step costs five
/// new evaluations plus one at commit, six in all; nothing is allocated: the stage vectors are fixed-size
/// fields of this ref struct, so they live on the caller's stack, and every loop runs over the system's
/// constant <see cref="IOdeSystem{TState}.Dimension"/> without bounds checks.</para>
/// </remarks>
/// <typeparam name="TSystem">The ODE system.</typeparam>
/// <typeparam name="TState">Its fixed-size state.</typeparam>
public ref struct CashKarpIntegrator<TSystem, TState>
    where TSystem : struct, IOdeSystem<TState>
    where TState : struct
{
    // Cash-Karp coupling coefficients. The nodes (1/5, 3/10, 3/5, 1, 7/8) are not needed: systems are autonomous.
    internal const double A21 = 1.0 / 5.0;
    internal const double A31 = 3.0 / 40.0, A32 = 9.0 / 40.0;
    internal const double A41 = 3.0 / 10.0, A42 = -9.0 / 10.0, A43 = 6.0 / 5.0;
    internal const double A51 = -11.0 / 54.0, A52 = 5.0 / 2.0, A53 = -70.0 / 27.0, A54 = 35.0 / 27.0;
    internal const double A61 = 1631.0 / 55296.0, A62 = 175.0 / 512.0, A63 = 575.0 / 13824.0;
    internal const double A64 = 44275.0 / 110592.0, A65 = 253.0 / 4096.0;

    // Fifth-order weights (propagated) and the differences to the fourth-order weights (error estimate).
    internal const double B1 = 37.0 / 378.0, B3 = 250.0 / 621.0, B4 = 125.0 / 594.0, B6 = 512.0 / 1771.0;
    internal const double E1 = B1 - (2825.0 / 27648.0);
    internal const double E3 = B3 - (18575.0 / 48384.0);
    internal const double E4 = B4 - (13525.0 / 55296.0);
    internal const double E5 = -277.0 / 14336.0;
    internal const double E6 = B6 - 0.25;

    // Not readonly on purpose: calling a method of a readonly field of an unconstrained-readonly
    // generic struct makes a defensive copy of the system on every evaluation.
#pragma warning disable IDE0044
    private TSystem _system;
#pragma warning restore IDE0044
    private TState _y;
    private TState _dydt;
    private TState _yNew;
    private TState _k2;
    private TState _k3;
    private TState _k4;
    private TState _k5;
    private TState _k6;
    private TState _tmp;
    private readonly StepControl _control;
    private double _hAccepted;
    private double _rootAccepted;

    /// <summary>Creates an integrator; all its storage is inside it (on the caller's stack).</summary>
    /// <param name="system">The system (copied; it is a struct).</param>
    /// <param name="control">Tolerances and step limits.</param>
    public CashKarpIntegrator(TSystem system, scoped in StepControl control)
    {
        // A constant of the specialised code: the check costs nothing at run time.
        if (Unsafe.SizeOf<TState>() != TSystem.Dimension * sizeof(double))
        {
            throw new ArgumentException($"{typeof(TState).Name} must hold exactly {TSystem.Dimension} doubles", nameof(system));
        }

        _system = system;
        _control = control;
        Evaluations = 0;
        MaxProjection = 0;
        AcceptedSteps = 0;
        RejectedSteps = 0;
    }

    /// <summary>Gets the committed state.</summary>
    [UnscopedRef]
    public readonly ref readonly TState State => ref _y;

    /// <summary>Gets f(<see cref="State"/>).</summary>
    [UnscopedRef]
    public readonly ref readonly TState Derivative => ref _dydt;

    /// <summary>Gets the result of the last trial step (not yet committed).</summary>
    [UnscopedRef]
    public readonly ref readonly TState Proposed => ref _yNew;

    /// <summary>Gets the number of right-hand-side evaluations so far.</summary>
    public long Evaluations { readonly get; private set; }

    /// <summary>Gets the number of committed steps.</summary>
    public int AcceptedSteps { readonly get; private set; }

    /// <summary>Gets the number of trial steps rejected by the error test.</summary>
    public int RejectedSteps { readonly get; private set; }

    /// <summary>Gets the largest invariant violation corrected at any commit (see <see cref="IOdeSystem{TState}.Project"/>).</summary>
    public double MaxProjection { readonly get; private set; }

    /// <summary>
    /// Gets or sets whether an accepted step's growth is also capped by the error's trend (<see cref="StepControl.PredictiveGrowth"/>).
    /// </summary>
    public bool Predictive { readonly get; set; }

    /// <summary>Gets the system, so a caller can read its constants.</summary>
    public readonly TSystem System => _system;

    /// <summary>Starts from <paramref name="y0"/>.</summary>
    /// <param name="y0">The start state.</param>
    public void Reset(in TState y0)
    {
        // A new start has no step history for the predictive cap.
        _hAccepted = 0;
        _rootAccepted = 0;
        _y = y0;
        _system.Evaluate(in _y, ref _dydt);
        Evaluations++;
    }

    /// <summary>
    /// Puts the integrator where another left off (the packet tracer hands a ray to the scalar code for an event and
    /// takes it back): state, derivative, proposed step and counters, with no evaluation.
    /// </summary>
    /// <param name="y">The state.</param>
    /// <param name="dydt">Its derivative (as the system evaluates it).</param>
    /// <param name="proposed">The last step's proposal.</param>
    /// <param name="evaluations">Evaluations so far.</param>
    /// <param name="accepted">Accepted steps so far.</param>
    /// <param name="rejected">Rejected steps so far.</param>
    /// <param name="maxProjection">The largest projection so far.</param>
    /// <param name="lastAccepted">
    /// The last accepted trial step and its error norm's <see cref="StepControl.PredictiveRoot"/> (0 for none), which the
    /// predictive cap reads.
    /// </param>
    internal void Restore(in TState y, in TState dydt, in TState proposed, long evaluations, int accepted, int rejected, double maxProjection, (double Step, double Root) lastAccepted)
    {
        _hAccepted = lastAccepted.Step;
        _rootAccepted = lastAccepted.Root;
        _y = y;
        _dydt = dydt;
        _yNew = proposed;
        Evaluations = evaluations;
        AcceptedSteps = accepted;
        RejectedSteps = rejected;
        MaxProjection = maxProjection;
    }

    /// <summary>
    /// Replaces one component of the committed state (for example a reflection of coordinates at an event).
    /// The derivative is stale until <see cref="Refresh"/> is called.
    /// </summary>
    /// <param name="index">The component, 0 to Dimension - 1.</param>
    /// <param name="value">Its new value.</param>
    public void SetComponent(int index, double value)
    {
        Of(ref _y)[index] = value;
    }

    /// <summary>Re-evaluates f at the committed state after <see cref="SetComponent"/> calls.</summary>
    public void Refresh()
    {
        _system.Evaluate(in _y, ref _dydt);
        Evaluations++;
    }

    /// <summary>f at <see cref="Proposed"/>. Costs one evaluation.</summary>
    /// <param name="derivative">Receives f there.</param>
    public void EvaluateProposed(ref TState derivative)
    {
        _system.Evaluate(in _yNew, ref derivative);
        Evaluations++;
    }

    /// <summary>f at a state the caller holds (such as a trial step's end kept aside). Costs one evaluation.</summary>
    /// <param name="state">The state.</param>
    /// <param name="derivative">Receives f there.</param>
    public void EvaluateAt(in TState state, ref TState derivative)
    {
        _system.Evaluate(in state, ref derivative);
        Evaluations++;
    }

    /// <summary>Replaces <see cref="Proposed"/> (with a state found between steps, such as an event's).</summary>
    /// <param name="state">The state.</param>
    public void Propose(in TState state)
    {
        _yNew = state;
    }

    /// <summary>
    /// A starting step from the usual estimate (Hairer, Norsett and Wanner, Solving ODE I, II.4),
    /// in the same error norm as the step control. Costs one evaluation.
    /// </summary>
    /// <returns>The suggested first step.</returns>
    public double InitialStep()
    {
        Span<double> y = Of(ref _y), dydt = Of(ref _dydt), tmp = Of(ref _tmp), k2 = Of(ref _k2);
        double d0 = 0, d1 = 0;
        for (int i = 0; i < y.Length; i++)
        {
            double scale = _control.Absolute + (_control.Relative * Math.Abs(y[i]));
            d0 = Math.Max(d0, Math.Abs(y[i]) / scale);
            d1 = Math.Max(d1, Math.Abs(dydt[i]) / scale);
        }

        double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
        h0 = Math.Min(h0, _control.MaxStep);
        for (int i = 0; i < y.Length; i++)
        {
            tmp[i] = y[i] + (h0 * dydt[i]);
        }

        _system.Evaluate(in _tmp, ref _k2);
        Evaluations++;
        double d2 = 0;
        for (int i = 0; i < y.Length; i++)
        {
            double scale = _control.Absolute + (_control.Relative * Math.Abs(y[i]));
            d2 = Math.Max(d2, Math.Abs(k2[i] - dydt[i]) / scale);
        }

        d2 /= h0;
        double dMax = Math.Max(d1, d2);
        // (0.01 / dMax)^(1/5), by the step control's fixed root where its range holds the argument (every ray a
        // camera starts): once a ray, but Newton's loop to its fixed point took six to nine divisions in a chain.
        double x = 0.01 / dMax;
        double h1 = dMax <= 1e-15 ? Math.Max(1e-6, h0 * 1e-3)
            : x >= DetMath.FixedRootLeast && x <= DetMath.FixedRootMost ? 1.0 / DetMath.InverseFifthRootFixed(x)
            : 1.0 / DetMath.InverseFifthRoot(x);
        double h = Math.Min(100 * h0, h1);
        return Math.Clamp(h, _control.MinStep, _control.MaxStep);
    }

    /// <summary>
    /// Finds an acceptable step of at most <paramref name="hMax"/>, leaving its result in
    /// <see cref="Proposed"/>. The state is not changed.
    /// </summary>
    /// <param name="h">In: the step to try. Out: the step to try next.</param>
    /// <param name="hMax">The most this step may be (for example a cap from the caller's geometry).</param>
    /// <param name="hTaken">The accepted step.</param>
    /// <returns>False when the step would have to be smaller than <see cref="StepControl.MinStep"/>.</returns>
    public bool TryAdvance(ref double h, double hMax, out double hTaken)
    {
        double limit = Math.Min(hMax, _control.MaxStep);
        double hTry = Math.Min(h, limit);
        while (true)
        {
            double err = StepExact(hTry);
            if (err <= 1.0)
            {
                hTaken = hTry;
                if (!Predictive)
                {
                    h = hTry * StepControl.Growth(err);
                    return true;
                }

                // One root for both factors: where the plain factor takes it, it is the same fixed root.
                double root = StepControl.PredictiveRoot(err);
                double growth = StepControl.PredictiveGrowth(StepControl.Growth(err, StepControl.Safety * root), hTry, _hAccepted, root, _rootAccepted);
                _hAccepted = hTry;
                _rootAccepted = root;
                h = hTry * growth;
                return true;
            }

            RejectedSteps++;

            // err^(-1/4) from basic operations only, so step sequences are the same on every machine.
            // NaN or infinite error (a stage left the domain): shrink as hard as allowed. A NaN step (from a NaN cap or
            // state) fails at once: "not at least the minimum" is true for NaN, where "below the minimum" is not, and
            // the loop must end whatever the input.
            double shrink = double.IsFinite(err) ? StepControl.Safety / Math.Sqrt(Math.Sqrt(err)) : StepControl.MaxShrink;
            hTry *= Math.Max(StepControl.MaxShrink, shrink);
            if (!(hTry >= _control.MinStep))
            {
                hTaken = 0;
                h = hTry;
                return false;
            }
        }
    }

    /// <summary>
    /// One Cash-Karp step of exactly <paramref name="h"/> from the committed state into
    /// <see cref="Proposed"/>. Costs five evaluations.
    /// </summary>
    /// <param name="h">The step.</param>
    /// <returns>The error norm of the step (NaN-safe: a non-finite estimate is returned as infinity).</returns>
    public double StepExact(double h)
    {
        int n = TSystem.Dimension;
        Span<double> y = Of(ref _y), k1 = Of(ref _dydt), tmp = Of(ref _tmp);
        Span<double> k2 = Of(ref _k2), k3 = Of(ref _k3), k4 = Of(ref _k4), k5 = Of(ref _k5), k6 = Of(ref _k6);

        for (int i = 0; i < n; i++)
        {
            tmp[i] = y[i] + (h * A21 * k1[i]);
        }

        _system.Evaluate(in _tmp, ref _k2);
        for (int i = 0; i < n; i++)
        {
            tmp[i] = y[i] + (h * ((A31 * k1[i]) + (A32 * k2[i])));
        }

        _system.Evaluate(in _tmp, ref _k3);
        for (int i = 0; i < n; i++)
        {
            tmp[i] = y[i] + (h * ((A41 * k1[i]) + (A42 * k2[i]) + (A43 * k3[i])));
        }

        _system.Evaluate(in _tmp, ref _k4);
        for (int i = 0; i < n; i++)
        {
            tmp[i] = y[i] + (h * ((A51 * k1[i]) + (A52 * k2[i]) + (A53 * k3[i]) + (A54 * k4[i])));
        }

        _system.Evaluate(in _tmp, ref _k5);
        for (int i = 0; i < n; i++)
        {
            tmp[i] = y[i] + (h * ((A61 * k1[i]) + (A62 * k2[i]) + (A63 * k3[i]) + (A64 * k4[i]) + (A65 * k5[i])));
        }

        _system.Evaluate(in _tmp, ref _k6);
        Evaluations += 5;

        double norm = 0;
        Span<double> yNew = Of(ref _yNew);
        for (int i = 0; i < n; i++)
        {
            yNew[i] = y[i] + (h * ((B1 * k1[i]) + (B3 * k3[i]) + (B4 * k4[i]) + (B6 * k6[i])));
            double err = h * ((E1 * k1[i]) + (E3 * k3[i]) + (E4 * k4[i]) + (E5 * k5[i]) + (E6 * k6[i]));
            double scale = _control.Absolute + (_control.Relative * Math.Max(Math.Max(Math.Abs(y[i]), Math.Abs(yNew[i])), _system.Threshold(i)));
            norm = Math.Max(norm, Math.Abs(err) / scale);
        }

        // Math.Max propagates NaN; make it an unambiguous rejection.
        return double.IsNaN(norm) ? double.PositiveInfinity : norm;
    }

    /// <summary>
    /// Makes <see cref="Proposed"/> the committed state, after the system's projection onto its invariants.
    /// Costs one evaluation.
    /// </summary>
    public void Commit()
    {
        MaxProjection = Math.Max(MaxProjection, _system.Project(ref _yNew));
        _y = _yNew;
        _system.Evaluate(in _y, ref _dydt);
        Evaluations++;
        AcceptedSteps++;
    }

    /// <summary>The components of a state as a span of the constant length Dimension.</summary>
    private static Span<double> Of(ref TState state) =>
        MemoryMarshal.CreateSpan(ref Unsafe.As<TState, double>(ref state), TSystem.Dimension);
}
