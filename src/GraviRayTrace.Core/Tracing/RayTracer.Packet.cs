using System;
using System.Runtime.CompilerServices;
using System.Runtime.Intrinsics;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Rays in packets: eight rays at once in AVX-512 registers (Vector512 of doubles), each lane with its own step size,
/// its own accept or reject and its own events, and a finished lane refilled with the next ray.
/// </summary>
/// <remarks>
/// <para>
/// Every ray's result is bit for bit what <see cref="Trace(in RayStart, in TraceBounds, in TraceSettings)"/> gives it,
/// whatever its lane mates: the packet runs the scalar tracer's own state machine per lane, and only the arithmetic
/// that dominates the time (the right-hand side with its sine and cosine, the six Cash-Karp stages, the error norm,
/// the projection and the commit) is done on whole packets, with the same operations in the same order (no fused
/// multiply-add on either path). What is rare or branchy (a ray's start, the step-size update, event location and
/// the event itself) is the scalar code, called on one lane's numbers. So images stay bit-identical for any thread
/// count and on any machine, with or without AVX-512.
/// </para>
/// <para>Invariant: a lane's scalar fields and its vector lanes always hold one ray's state at the same point.</para>
/// </remarks>
public static partial class RayTracer
{
    private const int Lanes = 8;

    /// <summary>Gets a value indicating whether this machine traces in packets (AVX-512 in hardware).</summary>
    public static bool PacketsAvailable => Vector512.IsHardwareAccelerated;

    /// <summary>
    /// Gets or sets a value indicating whether packets are used even without AVX-512 in hardware (slowly, in software):
    /// for tests of whole renders on any machine. Results do not depend on it, so tests running meanwhile are unaffected.
    /// </summary>
    internal static bool PacketsForced { get; set; }

    /// <summary>Traces many rays of one frame: in packets where the hardware has them, else one by one.</summary>
    /// <param name="starts">The rays.</param>
    /// <param name="bounds">What ends them (one frame's).</param>
    /// <param name="settings">Tolerance and budget.</param>
    /// <param name="results">One result per ray, in order.</param>
    /// <param name="packets">False forces the scalar path (to compare; the results are the same).</param>
    public static void TraceMany(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, bool packets = true)
    {
        if (results.Length < starts.Length)
        {
            throw new ArgumentException("need a result per ray", nameof(results));
        }

        if (!packets || !(PacketsAvailable || PacketsForced) || starts.Length < 2)
        {
            for (int i = 0; i < starts.Length; i++)
            {
                results[i] = Trace(starts[i], bounds, settings);
            }

            return;
        }

        TracePackets(starts, bounds, settings, results);
    }

    /// <summary>The packet path itself, with or without AVX-512 in hardware (without it, slowly; tests use this).</summary>
    /// <param name="starts">The rays.</param>
    /// <param name="bounds">What ends them.</param>
    /// <param name="settings">Tolerance and budget.</param>
    /// <param name="results">One result per ray.</param>
    internal static void TracePackets(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results)
    {
        var packet = new Packet();
        packet.Run(starts, bounds, settings, results);
    }

    [InlineArray(Lanes)]
    private struct LaneDoubles
    {
        private double _element;
    }

    /// <summary>One component of the state for every lane.</summary>
    [InlineArray(KerrPhotonSystem.StateSize)]
    private struct LaneState
    {
        private LaneDoubles _component;
    }

    /// <summary>What the scalar tracer keeps for a ray, per lane.</summary>
    private struct LaneRay
    {
        public int Ray;
        public RayProgress Progress;
        public PhotonConstants Constants;
        public double H;
        public double HTry;
        public double StepCap;
        public double HTaken;
        public bool Trying;
        public bool Commit;
        public long Evaluations;
        public int Accepted;
        public int Rejected;
        public double MaxProjection;
    }

    [InlineArray(Lanes)]
    private struct LaneRays
    {
        private LaneRay _element;
    }

    /// <summary>The per-ray constants of the equations, per lane, as <see cref="KerrPhotonSystem"/> derives them.</summary>
    private struct LaneConstants
    {
        public LaneDoubles A;
        public LaneDoubles Lambda;
        public LaneDoubles ALambda;
        public LaneDoubles C1;
        public LaneDoubles C2;
        public LaneDoubles C3;
        public LaneDoubles MetricA2;
        public LaneDoubles A2;
        public LaneDoubles Lambda2;
        public LaneDoubles Eta;
        public LaneDoubles U2;
        public LaneDoubles U3;
        public LaneDoubles U4;
    }

    /// <summary>The equations' constants as vectors, loaded once per step.</summary>
    private readonly struct VectorConstants
    {
        public readonly Vector512<double> A, Lambda, ALambda, C1, C2, C3, MetricA2, A2, Lambda2, Eta, U2, U3, U4, LambdaZero, Lambda2Zero;

        public VectorConstants(ref LaneConstants c)
        {
            A = Load(ref c.A);
            Lambda = Load(ref c.Lambda);
            ALambda = Load(ref c.ALambda);
            C1 = Load(ref c.C1);
            C2 = Load(ref c.C2);
            C3 = Load(ref c.C3);
            MetricA2 = Load(ref c.MetricA2);
            A2 = Load(ref c.A2);
            Lambda2 = Load(ref c.Lambda2);
            Eta = Load(ref c.Eta);
            U2 = Load(ref c.U2);
            U3 = Load(ref c.U3);
            U4 = Load(ref c.U4);
            LambdaZero = Vector512.Equals(Lambda, Vector512<double>.Zero);
            Lambda2Zero = Vector512.Equals(Lambda2, Vector512<double>.Zero);
        }
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> Load(ref LaneDoubles lanes) => Vector512.LoadUnsafe(ref lanes[0]);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void Store(Vector512<double> v, ref LaneDoubles lanes) => v.StoreUnsafe(ref lanes[0]);

    /// <summary>The packet: lanes of state, constants and scalar bookkeeping.</summary>
    private struct Packet
    {
        private LaneState _y;
        private LaneState _dydt;
        private LaneState _yNew;
        private LaneDoubles _hTry;
        private LaneDoubles _error;
        private LaneDoubles _growth;
        private LaneDoubles _growthScalar;
        private LaneDoubles _projection;
        private LaneConstants _constants;
        private LaneRays _lanes;
        private int _next;

        public void Run(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results)
        {
            var control = new StepControl(settings.Tolerance, settings.Tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
            int active = 0;
            for (int l = 0; l < Lanes; l++)
            {
                _lanes[l].Ray = -1;
                active += Fill(l, starts, bounds, settings, results) ? 1 : 0;
            }

            while (active > 0)
            {
                // Each lane at the top of the scalar loop: the budget, then TryAdvance's first try.
                for (int l = 0; l < Lanes; l++)
                {
                    ref LaneRay lane = ref _lanes[l];
                    if (lane.Ray < 0 || lane.Trying)
                    {
                        continue;
                    }

                    if (lane.Accepted >= settings.MaxSteps)
                    {
                        Finish(l, UndeterminedReason.StepBudget, starts, bounds, settings, results, ref active);
                        if (_lanes[l].Ray < 0 || _lanes[l].Trying)
                        {
                            continue;
                        }
                    }

                    ref LaneRay now = ref _lanes[l];
                    double limit = Math.Min(now.StepCap, control.MaxStep);
                    now.HTry = Math.Min(now.H, limit);
                    now.Trying = true;
                }

                for (int l = 0; l < Lanes; l++)
                {
                    _hTry[l] = _lanes[l].Ray < 0 ? 0 : _lanes[l].HTry;
                }

                StepExact(control);

                bool anyCommit = false;
                for (int l = 0; l < Lanes; l++)
                {
                    ref LaneRay lane = ref _lanes[l];
                    if (lane.Ray < 0)
                    {
                        continue;
                    }

                    lane.Evaluations += 5;
                    double err = _error[l];
                    if (err <= 1.0)
                    {
                        // TryAdvance's acceptance, then Advance's turning-point check, then the event flags.
                        double hTry = lane.HTry;
                        double growth = err == 0 ? StepControl.MaxGrowth
                            : _growthScalar[l] != 0 ? StepControl.Safety * DetMath.InverseFifthRoot(err)
                            : _growth[l];
                        lane.H = hTry * Math.Min(StepControl.MaxGrowth, Math.Max(1.0, growth));
                        lane.HTaken = hTry;
                        lane.Trying = false;
                        if (_yNew[KerrPhotonSystem.Chi][l] < 0 && !lane.Progress.ThroughPoles)
                        {
                            lane.Progress.ExtraRejections++;
                            lane.H = hTry * 0.25;
                            if (lane.H < TraceSettings.MinStep)
                            {
                                Finish(l, UndeterminedReason.StepUnderflow, starts, bounds, settings, results, ref active);
                            }

                            continue;
                        }

                        if (!new EventFlags(_y[KerrPhotonSystem.U][l], _yNew[KerrPhotonSystem.U][l], _yNew[KerrPhotonSystem.Chi][l], lane.Progress, bounds).Any)
                        {
                            lane.Commit = true;
                            anyCommit = true;
                            continue;
                        }

                        OnEventScalar(l, starts, bounds, settings, results, ref active);
                        continue;
                    }

                    lane.Rejected++;
                    double shrink = double.IsFinite(err) ? StepControl.Safety / Math.Sqrt(Math.Sqrt(err)) : StepControl.MaxShrink;
                    lane.HTry *= Math.Max(StepControl.MaxShrink, shrink);
                    if (!(lane.HTry >= control.MinStep))
                    {
                        lane.H = lane.HTry;
                        lane.Trying = false;
                        Finish(l, UndeterminedReason.StepUnderflow, starts, bounds, settings, results, ref active);
                    }
                }

                if (anyCommit)
                {
                    CommitMarked();
                }
            }
        }

        /// <summary>Loads the next unstarted ray into a lane (scalar start, as the tracer's own).</summary>
        /// <returns>Whether the lane holds a ray.</returns>
        private bool Fill(int l, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results)
        {
            while (_next < starts.Length)
            {
                int index = _next++;
                ref readonly RayStart start = ref starts[index];
                var integrator = Begin(start, bounds, settings);
                var ray = new RayProgress(start);
                if (ray.Equatorial && bounds.HasDisc && bounds.InDisc(1 / start.State[KerrPhotonSystem.U]))
                {
                    results[index] = ray.Finish(ref integrator, RayOutcome.Disc, HalfPi, 0, start.Distance);
                    continue;
                }

                double stepCap = start.Constants.MinoPolarPeriod() / 8;
                double h = integrator.InitialStep();
                ref LaneRay lane = ref _lanes[l];
                lane = new LaneRay
                {
                    Ray = index,
                    Progress = ray,
                    Constants = start.Constants,
                    H = h,
                    StepCap = stepCap,
                    Evaluations = integrator.Evaluations,
                    Accepted = integrator.AcceptedSteps,
                    Rejected = integrator.RejectedSteps,
                    MaxProjection = integrator.MaxProjection,
                };
                Put(l, integrator.State, integrator.Derivative);
                SetConstants(l, start.Constants, bounds.Metric);
                return true;
            }

            _lanes[l].Ray = -1;
            return false;
        }

        private void SetConstants(int l, in PhotonConstants c, in KerrMetric metric)
        {
            // As KerrPhotonSystem's constructor derives them.
            _constants.A[l] = c.Spin;
            _constants.Lambda[l] = c.Lambda;
            _constants.ALambda[l] = c.Spin * c.Lambda;
            _constants.C1[l] = c.U2;
            _constants.C2[l] = 1.5 * c.U3;
            _constants.C3[l] = 2 * c.U4;
            _constants.MetricA2[l] = metric.A2;
            _constants.A2[l] = c.A2;
            _constants.Lambda2[l] = c.Lambda2;
            _constants.Eta[l] = c.Eta;
            _constants.U2[l] = c.U2;
            _constants.U3[l] = c.U3;
            _constants.U4[l] = c.U4;
        }

        private void Put(int l, in KerrState y, in KerrState dydt)
        {
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                _y[i][l] = y[i];
                _dydt[i][l] = dydt[i];
            }
        }

        /// <summary>A scalar integrator where lane <paramref name="l"/> stands.</summary>
        private readonly CashKarpIntegrator<KerrPhotonSystem, KerrState> Resume(int l, in TraceBounds bounds, in TraceSettings settings)
        {
            ref readonly LaneRay lane = ref _lanes[l];
            var system = new KerrPhotonSystem(lane.Constants, bounds.Metric);
            var control = new StepControl(settings.Tolerance, settings.Tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
            var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(system, control);
            KerrState y = default, dydt = default, proposed = default;
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                y[i] = _y[i][l];
                dydt[i] = _dydt[i][l];
                proposed[i] = _yNew[i][l];
            }

            integrator.Restore(y, dydt, proposed, lane.Evaluations, lane.Accepted, lane.Rejected, lane.MaxProjection);
            return integrator;
        }

        /// <summary>The scalar tracer's event step for one lane: locate, step there, commit, handle.</summary>
        private void OnEventScalar(int l, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, ref int active)
        {
            var integrator = Resume(l, bounds, settings);
            ref LaneRay lane = ref _lanes[l];
            EventKind kind = FirstEvent(ref integrator, lane.Progress, bounds, lane.HTaken, out double tEvent);
            NoRayObserver none = default;
            RayResult? result;
            if (kind == EventKind.None)
            {
                // As the scalar loop does when no located time is finite (a NaN step): commit and go on.
                integrator.Commit();
                lane.Progress.Mino += lane.HTaken;
                result = null;
            }
            else
            {
                integrator.StepExact(tEvent);
                integrator.Commit();
                lane.Progress.Mino += tEvent;
                result = OnEvent(ref integrator, ref lane.Progress, ref none, bounds, kind);
            }

            if (result is RayResult done)
            {
                results[lane.Ray] = done;
                if (!Fill(l, starts, bounds, settings, results))
                {
                    active--;
                }

                return;
            }

            lane.Evaluations = integrator.Evaluations;
            lane.Accepted = integrator.AcceptedSteps;
            lane.Rejected = integrator.RejectedSteps;
            lane.MaxProjection = integrator.MaxProjection;
            Put(l, integrator.State, integrator.Derivative);
        }

        private void Finish(int l, UndeterminedReason reason, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, ref int active)
        {
            var integrator = Resume(l, bounds, settings);
            ref LaneRay lane = ref _lanes[l];
            results[lane.Ray] = lane.Progress.Undetermined(ref integrator, reason);
            if (!Fill(l, starts, bounds, settings, results))
            {
                active--;
            }
        }

        /// <summary>
        /// <see cref="CashKarpIntegrator{TSystem, TState}.StepExact"/> on every lane with its own step: the proposal
        /// and the error norm.
        /// </summary>
        private void StepExact(in StepControl control)
        {
            var c = new VectorConstants(ref _constants);
            Vector512<double> h = Load(ref _hTry);
            Vector512<double> y0 = Load(ref _y[0]), y1 = Load(ref _y[1]), y2 = Load(ref _y[2]), y3 = Load(ref _y[3]), y4 = Load(ref _y[4]);
            Vector512<double> k10 = Load(ref _dydt[0]), k11 = Load(ref _dydt[1]), k12 = Load(ref _dydt[2]), k13 = Load(ref _dydt[3]), k14 = Load(ref _dydt[4]);
            Vector512<double> a21 = Vector512.Create(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A21);

            Vector512<double> hA21 = h * a21;
            Evaluate(c, y0 + (hA21 * k10), y1 + (hA21 * k11), y2 + (hA21 * k12), y3 + (hA21 * k13), out Vector512<double> k20, out Vector512<double> k21, out Vector512<double> k22, out Vector512<double> k23, out _);

            Vector512<double> a31 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A31), a32 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A32);
            Evaluate(
                c,
                y0 + (h * ((a31 * k10) + (a32 * k20))),
                y1 + (h * ((a31 * k11) + (a32 * k21))),
                y2 + (h * ((a31 * k12) + (a32 * k22))),
                y3 + (h * ((a31 * k13) + (a32 * k23))),
                out Vector512<double> k30,
                out Vector512<double> k31,
                out Vector512<double> k32,
                out Vector512<double> k33,
                out Vector512<double> k34);

            Vector512<double> a41 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A41), a42 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A42), a43 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A43);
            Evaluate(
                c,
                y0 + (h * (((a41 * k10) + (a42 * k20)) + (a43 * k30))),
                y1 + (h * (((a41 * k11) + (a42 * k21)) + (a43 * k31))),
                y2 + (h * (((a41 * k12) + (a42 * k22)) + (a43 * k32))),
                y3 + (h * (((a41 * k13) + (a42 * k23)) + (a43 * k33))),
                out Vector512<double> k40,
                out Vector512<double> k41,
                out Vector512<double> k42,
                out Vector512<double> k43,
                out Vector512<double> k44);

            Vector512<double> a51 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A51), a52 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A52), a53 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A53), a54 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A54);
            Evaluate(
                c,
                y0 + (h * ((((a51 * k10) + (a52 * k20)) + (a53 * k30)) + (a54 * k40))),
                y1 + (h * ((((a51 * k11) + (a52 * k21)) + (a53 * k31)) + (a54 * k41))),
                y2 + (h * ((((a51 * k12) + (a52 * k22)) + (a53 * k32)) + (a54 * k42))),
                y3 + (h * ((((a51 * k13) + (a52 * k23)) + (a53 * k33)) + (a54 * k43))),
                out Vector512<double> k50,
                out Vector512<double> k51,
                out Vector512<double> k52,
                out Vector512<double> k53,
                out Vector512<double> k54);

            Vector512<double> a61 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A61), a62 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A62), a63 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A63), a64 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A64), a65 = V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.A65);
            Evaluate(
                c,
                y0 + (h * (((((a61 * k10) + (a62 * k20)) + (a63 * k30)) + (a64 * k40)) + (a65 * k50))),
                y1 + (h * (((((a61 * k11) + (a62 * k21)) + (a63 * k31)) + (a64 * k41)) + (a65 * k51))),
                y2 + (h * (((((a61 * k12) + (a62 * k22)) + (a63 * k32)) + (a64 * k42)) + (a65 * k52))),
                y3 + (h * (((((a61 * k13) + (a62 * k23)) + (a63 * k33)) + (a64 * k43)) + (a65 * k53))),
                out Vector512<double> k60,
                out Vector512<double> k61,
                out Vector512<double> k62,
                out Vector512<double> k63,
                out Vector512<double> k64);

            // Phi is not an input of the equations: its stage values are used only here, as in the scalar step.
            Vector512<double> norm = Vector512<double>.Zero;
            Vector512<double> absolute = V(control.Absolute), relative = V(control.Relative);
            Component(ref _yNew[0], ref norm, h, y0, k10, k30, k40, k50, k60, absolute, relative);
            Component(ref _yNew[1], ref norm, h, y1, k11, k31, k41, k51, k61, absolute, relative);
            Component(ref _yNew[2], ref norm, h, y2, k12, k32, k42, k52, k62, absolute, relative);
            Component(ref _yNew[3], ref norm, h, y3, k13, k33, k43, k53, k63, absolute, relative);
            Component(ref _yNew[4], ref norm, h, y4, k14, k34, k44, k54, k64, absolute, relative);
            norm = Vector512.ConditionalSelect(Vector512.IsNaN(norm), V(double.PositiveInfinity), norm);
            Store(norm, ref _error);

            // TryAdvance's growth factor, Safety * err^(-1/5), for every lane at once (used where the step is accepted).
            Store(V(StepControl.Safety) * DetMath.InverseFifthRoot(norm, out Vector512<double> scalarLanes), ref _growth);
            Store(scalarLanes, ref _growthScalar);
        }

        /// <summary>One component's fifth-order proposal and its share of the error norm, in the scalar order.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Component(ref LaneDoubles proposed, ref Vector512<double> norm, Vector512<double> h, Vector512<double> y, Vector512<double> k1, Vector512<double> k3, Vector512<double> k4, Vector512<double> k5, Vector512<double> k6, Vector512<double> absolute, Vector512<double> relative)
        {
            Vector512<double> yNew = y + (h * ((((V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.B1) * k1) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.B3) * k3)) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.B4) * k4)) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.B6) * k6)));
            Vector512<double> err = h * (((((V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.E1) * k1) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.E3) * k3)) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.E4) * k4)) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.E5) * k5)) + (V(CashKarpIntegrator<KerrPhotonSystem, KerrState>.E6) * k6));
            Vector512<double> scale = absolute + (relative * Vector512.Max(Vector512.Abs(y), Vector512.Abs(yNew)));
            norm = Vector512.Max(norm, Vector512.Abs(err) / scale);
            Store(yNew, ref proposed);
        }

        /// <summary>
        /// <see cref="CashKarpIntegrator{TSystem, TState}.Commit"/> for the lanes marked: project the proposal, make it
        /// the state, evaluate its derivative. Unmarked lanes keep their state.
        /// </summary>
        private void CommitMarked()
        {
            var c = new VectorConstants(ref _constants);
            Vector512<double> u = Load(ref _yNew[0]), pu = Load(ref _yNew[1]), chi = Load(ref _yNew[2]), pChi = Load(ref _yNew[3]), phi = Load(ref _yNew[4]);
            Project(c, ref u, ref pu, ref chi, ref pChi, out Vector512<double> projection);
            Evaluate(c, u, pu, chi, pChi, out Vector512<double> d0, out Vector512<double> d1, out Vector512<double> d2, out Vector512<double> d3, out Vector512<double> d4);
            Store(projection, ref _projection);
            Span<double> mask = stackalloc double[Lanes];
            for (int l = 0; l < Lanes; l++)
            {
                mask[l] = _lanes[l].Commit ? BitConverter.Int64BitsToDouble(-1) : 0;
            }

            Vector512<double> m = Vector512.Create((ReadOnlySpan<double>)mask);
            Blend(ref _y[0], m, u);
            Blend(ref _y[1], m, pu);
            Blend(ref _y[2], m, chi);
            Blend(ref _y[3], m, pChi);
            Blend(ref _y[4], m, phi);
            Blend(ref _dydt[0], m, d0);
            Blend(ref _dydt[1], m, d1);
            Blend(ref _dydt[2], m, d2);
            Blend(ref _dydt[3], m, d3);
            Blend(ref _dydt[4], m, d4);
            for (int l = 0; l < Lanes; l++)
            {
                ref LaneRay lane = ref _lanes[l];
                if (!lane.Commit)
                {
                    continue;
                }

                lane.Commit = false;
                lane.MaxProjection = Math.Max(lane.MaxProjection, _projection[l]);
                lane.Evaluations++;
                lane.Accepted++;
                lane.Progress.Mino += lane.HTaken;
            }
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Blend(ref LaneDoubles lanes, Vector512<double> mask, Vector512<double> value) =>
            Store(Vector512.ConditionalSelect(mask, value, Load(ref lanes)), ref lanes);

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static Vector512<double> V(double x) => Vector512.Create(x);

        /// <summary><see cref="KerrPhotonSystem.Evaluate"/> on every lane (phi is not an input).</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Evaluate(in VectorConstants c, Vector512<double> u, Vector512<double> pu, Vector512<double> chi, Vector512<double> pChi, out Vector512<double> du, out Vector512<double> dpu, out Vector512<double> dchi, out Vector512<double> dpChi, out Vector512<double> dphi)
        {
            (Vector512<double> sin, Vector512<double> cos) = DetMath.SinCos(chi);
            Vector512<double> inverseSin2 = Vector512<double>.One / (sin * sin);
            Vector512<double> deltaOverR2 = (Vector512<double>.One - (V(2) * u)) + ((c.MetricA2 * u) * u);
            du = pu;
            dpu = u * (c.C1 + (u * (c.C2 + (u * c.C3))));
            dchi = pChi;
            dpChi = PolarForce(c, sin, cos, inverseSin2);
            Vector512<double> lambdaTwist = Vector512.ConditionalSelect(c.LambdaZero, Vector512<double>.Zero, c.Lambda * inverseSin2);
            dphi = ((((c.A * u) * (V(2) - (c.ALambda * u))) / deltaOverR2)) + lambdaTwist;
        }

        /// <summary><see cref="PhotonConstants.PolarForce"/> on every lane.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static Vector512<double> PolarForce(in VectorConstants c, Vector512<double> sin, Vector512<double> cos, Vector512<double> inverseSin2)
        {
            Vector512<double> lambdaForce = Vector512.ConditionalSelect(c.Lambda2Zero, Vector512<double>.Zero, ((c.Lambda2 * cos) * inverseSin2) / sin);
            return (((-c.A2) * sin) * cos) + lambdaForce;
        }

        /// <summary><see cref="KerrPhotonSystem.Project"/> on every lane.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Project(in VectorConstants c, ref Vector512<double> u, ref Vector512<double> pu, ref Vector512<double> chi, ref Vector512<double> pChi, out Vector512<double> projection)
        {
            Vector512<double> u2 = u * u;
            Vector512<double> potential = Vector512<double>.One + (u2 * (c.U2 + (u * (c.U3 + (u * c.U4)))));
            Vector512<double> g = (pu * pu) - potential;
            Vector512<double> dU = u * ((V(2) * c.U2) + (u * ((V(3) * c.U3) + ((V(4) * c.U4) * u))));
            Vector512<double> norm2 = (dU * dU) + ((V(4) * pu) * pu);
            Vector512<double> radial = Vector512.GreaterThan(norm2, Vector512<double>.Zero) & IsFinite(g);
            Vector512<double> k = g / norm2;
            Vector512<double> uNew = u + (k * dU);
            Vector512<double> puNew = pu - ((V(2) * k) * pu);
            u = Vector512.ConditionalSelect(radial, uNew, u);
            pu = Vector512.ConditionalSelect(radial, puNew, pu);

            (Vector512<double> sin, Vector512<double> cos) = DetMath.SinCos(chi);
            Vector512<double> inverseSin2 = Vector512<double>.One / (sin * sin);
            Vector512<double> c2 = cos * cos;
            Vector512<double> lambdaTerm = Vector512.ConditionalSelect(c.Lambda2Zero, Vector512<double>.Zero, (c.Lambda2 * c2) * inverseSin2);
            Vector512<double> theta = (c.Eta + (c.A2 * c2)) - lambdaTerm;
            Vector512<double> dTheta = V(2) * PolarForce(c, sin, cos, inverseSin2);
            Vector512<double> gPolar = (pChi * pChi) - theta;
            Vector512<double> normPolar2 = (dTheta * dTheta) + ((V(4) * pChi) * pChi);
            Vector512<double> polar = Vector512.GreaterThan(normPolar2, Vector512<double>.Zero) & IsFinite(gPolar) & IsFinite(normPolar2);
            Vector512<double> kPolar = gPolar / normPolar2;
            Vector512<double> chiNew = chi + (kPolar * dTheta);
            Vector512<double> pChiNew = pChi - ((V(2) * kPolar) * pChi);
            chi = Vector512.ConditionalSelect(polar, chiNew, chi);
            pChi = Vector512.ConditionalSelect(polar, pChiNew, pChi);
            projection = Vector512.Max(Vector512.Abs(g), Vector512.Abs(gPolar));
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static Vector512<double> IsFinite(Vector512<double> x) => Vector512.LessThan(Vector512.Abs(x), V(double.PositiveInfinity));
    }
}
