using System;
using System.Diagnostics.CodeAnalysis;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Adaptive embedded Runge-Kutta 5(4) integrator with the Cash-Karp coefficients
/// (J. R. Cash and A. H. Karp, ACM TOMS 16 (1990) 201, Table 1; Numerical Recipes 2nd ed. eq. 16.2.6).
/// It knows nothing of the system it integrates: the system is a struct type argument. Its arithmetic is
/// <see cref="CashKarpStages"/> and <see cref="StepControl"/>'s, on one lane, which the packet tracer runs on sixteen.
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
        Lane1 absolute = _control.Absolute, relative = _control.Relative;
        Lane1 d0 = 0, d1 = 0;
        for (int i = 0; i < y.Length; i++)
        {
            CashKarpStages.FirstScales(ref d0, ref d1, y[i], dydt[i], absolute, relative);
        }

        double h0 = CashKarpStages.FirstTrial(d0, d1, _control.MaxStep).Value;
        for (int i = 0; i < y.Length; i++)
        {
            tmp[i] = y[i] + (h0 * dydt[i]);
        }

        _system.Evaluate(in _tmp, ref _k2);
        Evaluations++;
        Lane1 d2 = 0;
        for (int i = 0; i < y.Length; i++)
        {
            d2 = CashKarpStages.FirstChange<Lane1>(d2, y[i], dydt[i], k2[i], absolute, relative);
        }

        // The root by the step control's fixed root where its range holds the argument (every ray a camera starts):
        // once a ray, but Newton's loop to its fixed point took six to nine divisions in a chain.
        double h = CashKarpStages.FirstStep<Lane1>(h0, d1, d2, _control.MinStep, _control.MaxStep, out Lane1 outOfRange).Value;
        return Lane1.IsSet(outOfRange) ? CashKarpStages.FirstStepGeneral(h0, d1.Value, d2.Value, _control.MinStep, _control.MaxStep) : h;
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
                    // The plain factor: AcceptedGrowth's for a lane without the predictive control, with no masks.
                    h = hTry * StepControl.Growth(err);
                    return true;
                }

                double growth = StepControl.AcceptedGrowth<Lane1>(err, hTry, _hAccepted, _rootAccepted, Lane1.Mask(true), out Lane1 root).Value;
                _hAccepted = hTry;
                _rootAccepted = root.Value;
                h = hTry * growth;
                return true;
            }

            RejectedSteps++;

            // A NaN step (from a NaN cap or state) fails at once: "not at least the minimum" is true for NaN, where
            // "below the minimum" is not, and the loop must end whatever the input.
            hTry = StepControl.Retry<Lane1>(hTry, err).Value;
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
        // The stages' inputs for the components the system reads (a constant of the specialised code); the rest of the
        // scratch state is never read.
        int n = TSystem.Dimension, inputs = Math.Min(TSystem.Inputs, n);
        Span<double> y = Of(ref _y), k1 = Of(ref _dydt), tmp = Of(ref _tmp);
        Span<double> k2 = Of(ref _k2), k3 = Of(ref _k3), k4 = Of(ref _k4), k5 = Of(ref _k5), k6 = Of(ref _k6);

        for (int i = 0; i < inputs; i++)
        {
            tmp[i] = CashKarpStages.Stage2<Lane1>(y[i], h, k1[i]).Value;
        }

        _system.Evaluate(in _tmp, ref _k2);
        for (int i = 0; i < inputs; i++)
        {
            tmp[i] = CashKarpStages.Stage3<Lane1>(y[i], h, k1[i], k2[i]).Value;
        }

        _system.Evaluate(in _tmp, ref _k3);
        for (int i = 0; i < inputs; i++)
        {
            tmp[i] = CashKarpStages.Stage4<Lane1>(y[i], h, k1[i], k2[i], k3[i]).Value;
        }

        _system.Evaluate(in _tmp, ref _k4);
        for (int i = 0; i < inputs; i++)
        {
            tmp[i] = CashKarpStages.Stage5<Lane1>(y[i], h, k1[i], k2[i], k3[i], k4[i]).Value;
        }

        _system.Evaluate(in _tmp, ref _k5);
        for (int i = 0; i < inputs; i++)
        {
            tmp[i] = CashKarpStages.Stage6<Lane1>(y[i], h, k1[i], k2[i], k3[i], k4[i], k5[i]).Value;
        }

        _system.Evaluate(in _tmp, ref _k6);
        Evaluations += 5;

        Lane1 norm = 0, absolute = _control.Absolute, relative = _control.Relative;
        Span<double> yNew = Of(ref _yNew);
        for (int i = 0; i < n; i++)
        {
            Lane1 proposed = CashKarpStages.Fifth<Lane1>(y[i], h, k1[i], k3[i], k4[i], k6[i]);
            yNew[i] = proposed.Value;
            norm = Lane1.Max(norm, CashKarpStages.ErrorShare<Lane1>(y[i], proposed, h, k1[i], k3[i], k4[i], k5[i], k6[i], absolute, relative, _system.Threshold(i)));
        }

        return CashKarpStages.Norm(norm).Value;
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
