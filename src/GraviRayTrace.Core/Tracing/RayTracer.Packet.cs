using System;
using System.Numerics;
using System.Runtime.CompilerServices;
using System.Runtime.Intrinsics;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;
using CA = GraviRayTrace.Numerics.CashKarpIntegrator<GraviRayTrace.Spacetime.KerrPhotonSystem, GraviRayTrace.Spacetime.KerrState>;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Rays in packets of sixteen, each lane with its own step size, its own accept or reject and its own events, and a
/// finished lane refilled with the next ray: in two AVX-512 registers where the processor has AVX-512, else in four
/// 256-bit registers (AVX2), else one ray at a time; eight 128-bit registers (NEON, SSE) on request.
/// </summary>
/// <remarks>
/// <para>
/// Every ray's result is bit for bit what <see cref="Trace(in RayStart, in TraceBounds, in TraceSettings)"/> gives it,
/// whatever its lane mates and whatever the width: the packet runs the scalar tracer's own state machine per lane,
/// and only the arithmetic that dominates the time (the right-hand side with its sine and cosine, the six Cash-Karp
/// stages, the error norm, the projection and the commit) is done on whole packets, with the same operations in the
/// same order (no fused multiply-add on either path), and so are a trial's common outcomes (accepted with no event,
/// or rejected and retried: four lane-steps in five). What is rare or branchy (a ray's start, the trials that meet an
/// event, event location and the event itself) is the scalar code, called on one lane's numbers. So images stay
/// bit-identical for any thread count and on any machine.
/// </para>
/// <para>
/// The packet code is written once against <see cref="ILanes{TSelf}"/> and compiled for each width (a struct type
/// argument), as TensorPrimitives does with its operators. Sixteen lanes in every width are two registers of AVX-512
/// (or four of AVX2): independent chains that fill each other's latencies.
/// </para>
/// <para>
/// Invariants: a lane's vector lanes always hold one ray's state at the same point; the numbers of the common paths
/// (the step sizes, the mode, the counts, Mino) are held per lane in the packet, and the lane's own fields hold them
/// only between <c>ToLane</c> and <c>FromLane</c>, around the scalar code that runs on that lane.
/// </para>
/// </remarks>
public static partial class RayTracer
{
    private const int Lanes = LaneBits.Count;

    /// <summary>Gets a mask lane's true, as a double (all bits set).</summary>
    private static double AllBits => BitConverter.Int64BitsToDouble(-1);

    /// <summary>The register widths a packet can run in.</summary>
    public enum PacketWidth
    {
        /// <summary>One ray at a time (no packets).</summary>
        None,

        /// <summary>Sixteen lanes in eight 128-bit registers.</summary>
        Eight128,

        /// <summary>Sixteen lanes in four 256-bit registers.</summary>
        Four256,

        /// <summary>Sixteen lanes in two 512-bit registers.</summary>
        Two512,
    }

    /// <summary>Gets what the packets run in on this machine, for reports.</summary>
    public static string PacketDescription => Width switch
    {
        PacketWidth.Two512 => "16 lanes in two AVX-512 registers" + (Lanes512.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        PacketWidth.Four256 => "16 lanes in four 256-bit registers" + (Lanes256.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        PacketWidth.Eight128 => "16 lanes in eight 128-bit registers" + (Lanes128.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        _ => "none: this processor has no vector registers .NET uses, rays are traced one at a time",
    };

    /// <summary>
    /// Gets or sets the width packets are forced to (null: the machine's), in software where the machine lacks it: for
    /// tests of whole renders and for benchmarks of both widths. Results do not depend on it.
    /// </summary>
    public static PacketWidth? ForcedWidth { get; set; }

    /// <summary>Gets the width the renderer's packets run in.</summary>
    public static PacketWidth Width => ForcedWidth ?? MachineWidth;

    /// <summary>
    /// The machine's width: AVX-512, else AVX2, else one ray at a time. AVX-512 is taken wherever the processor has it,
    /// also where the runtime prefers 256-bit vectors by default (<see cref="Vector512.IsHardwareAccelerated"/> false):
    /// the Vector512 operations still run in AVX-512 registers there, and were as fast as 256-bit registers or faster
    /// in most of the runs on such a Xeon (README). 128-bit registers are not chosen by default: on this x64 machine
    /// sixteen lanes in eight of them ran at 0.55 times one ray at a time (the registers spill), and on Arm64 (NEON,
    /// twice the registers) they are not measured yet (<c>graviray bench film --packets 128</c> against
    /// <c>--packets off</c> would tell).
    /// </summary>
    private static PacketWidth MachineWidth =>
        Lanes512.IsHardwareAccelerated ? PacketWidth.Two512
        : Lanes256.IsHardwareAccelerated ? PacketWidth.Four256
        : PacketWidth.None;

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

        PacketWidth width = packets && starts.Length >= 2 ? Width : PacketWidth.None;
        if (width == PacketWidth.None)
        {
            for (int i = 0; i < starts.Length; i++)
            {
                results[i] = Trace(starts[i], bounds, settings);
            }

            return;
        }

        TracePackets(starts, bounds, settings, results, width);
    }

    /// <summary>The packet path itself, in the width given (where the machine lacks it, slowly, in software; tests use this).</summary>
    /// <param name="starts">The rays.</param>
    /// <param name="bounds">What ends them.</param>
    /// <param name="settings">Tolerance and budget.</param>
    /// <param name="results">One result per ray.</param>
    /// <param name="width">The registers: any width but <see cref="PacketWidth.None"/>.</param>
    internal static void TracePackets(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, PacketWidth width)
    {
        switch (width)
        {
            case PacketWidth.Two512:
                new Packet<Lanes512>().Run(starts, bounds, settings, results);
                break;
            case PacketWidth.Four256:
                new Packet<Lanes256>().Run(starts, bounds, settings, results);
                break;
            case PacketWidth.Eight128:
                new Packet<Lanes128>().Run(starts, bounds, settings, results);
                break;
            default:
                throw new ArgumentOutOfRangeException(nameof(width), width, "a packet width");
        }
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

    /// <summary>The stage derivatives k2 to k6 of a Cash-Karp step, for every lane (k1 is the state's derivative).</summary>
    [InlineArray(5)]
    private struct LaneStages
    {
        private LaneState _stage;
    }

    /// <summary>Gets rows 3 to 6 of the Cash-Karp tableau (row 2 is <see cref="CA.A21"/> alone).</summary>
    private static ReadOnlySpan<double> StageRow3 => [CA.A31, CA.A32];

    private static ReadOnlySpan<double> StageRow4 => [CA.A41, CA.A42, CA.A43];

    private static ReadOnlySpan<double> StageRow5 => [CA.A51, CA.A52, CA.A53, CA.A54];

    private static ReadOnlySpan<double> StageRow6 => [CA.A61, CA.A62, CA.A63, CA.A64, CA.A65];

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
        public LaneMode Mode;
        public bool Commit;
        public bool EventPending;

        // FirstEvent's progress through the flagged events: the trial step's end (every search starts from it), those
        // left to consider (EventFlags.Candidates' bits), the first found so far and whether the proposal holds its state.
        public EventFlags Flags;
        public KerrState Trial;
        public uint Candidates;
        public EventKind Kind;
        public double TEvent;
        public bool InProposal;

        // What the trial was aimed at (Aim), and what the trial that met the event was aimed at (None: not aimed), for
        // FirstEvent's AimedEvent.
        public EventKind AimedAt;
        public EventKind Aimed;

        // Locate's search for the event being located (it holds the step to try next).
        public EventKind Locating;
        public int X;
        public int P;
        public double Target;
        public EventSearch Search;
        public long Evaluations;
        public int Accepted;
        public int Rejected;
        public double MaxProjection;
    }

    /// <summary>Where a lane is in the scalar tracer's loop, that is, what its next packet step is for.</summary>
    private enum LaneMode
    {
        /// <summary>At the top of the loop: the budget, then a new trial step.</summary>
        Idle,

        /// <summary>TryAdvance's trial (retried after a rejection).</summary>
        Trying,

        /// <summary>Locate's step to t, for the event being located.</summary>
        Locating,

        /// <summary>FirstEvent's result: the step to the first event, then its commit and the event.</summary>
        Final,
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
        public LaneDoubles PolarMomentumBound;
    }

    /// <summary>
    /// The equations' constants as vectors, each loaded where it is used: a view of the packet's
    /// <see cref="LaneConstants"/>, one reference wide (a struct of the fifteen vectors was zeroed and copied, a
    /// kilobyte, at every step and commit).
    /// </summary>
    private readonly ref struct VectorConstants<TLanes>
        where TLanes : struct, ILanes<TLanes>
    {
        private readonly ref LaneConstants _c;

        public VectorConstants(ref LaneConstants c)
        {
            _c = ref c;
        }

        public TLanes A
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.A);
        }

        public TLanes Lambda
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.Lambda);
        }

        public TLanes ALambda
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.ALambda);
        }

        public TLanes C1
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.C1);
        }

        public TLanes C2
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.C2);
        }

        public TLanes C3
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.C3);
        }

        public TLanes MetricA2
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.MetricA2);
        }

        public TLanes A2
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.A2);
        }

        public TLanes Lambda2
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.Lambda2);
        }

        public TLanes Eta
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.Eta);
        }

        public TLanes U2
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.U2);
        }

        public TLanes U3
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.U3);
        }

        public TLanes U4
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => Load<TLanes>(ref _c.U4);
        }

        public TLanes LambdaZero
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => TLanes.Equal(Lambda, TLanes.Create(0));
        }

        public TLanes Lambda2Zero
        {
            [MethodImpl(MethodImplOptions.AggressiveInlining)]
            get => TLanes.Equal(Lambda2, TLanes.Create(0));
        }
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static TLanes Load<TLanes>(ref LaneDoubles lanes)
        where TLanes : struct, ILanes<TLanes> => TLanes.Load(ref lanes[0]);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void Store<TLanes>(TLanes v, ref LaneDoubles lanes)
        where TLanes : struct, ILanes<TLanes> => TLanes.Store(v, ref lanes[0]);

    /// <summary>The packet: lanes of state, constants and scalar bookkeeping.</summary>
    /// <typeparam name="TLanes">The registers the arithmetic runs in.</typeparam>
    private struct Packet<TLanes>
        where TLanes : struct, ILanes<TLanes>
    {
        private LaneState _y;
        private LaneState _dydt;
        private LaneState _yNew;
        private LaneStages _k;
        private LaneDoubles _hTry;
        private LaneDoubles _error;
        private LaneDoubles _tolerance;
        private LaneDoubles _growth;

        // CashKarpIntegrator.Predictive and its last accepted step and root, per lane (all bits set: predictive), and
        // the trial's StepControl.PredictiveRoot (0 where not taken).
        private LaneDoubles _predictive;
        private LaneDoubles _hAccepted;
        private LaneDoubles _rootAccepted;
        private LaneDoubles _root;

        // The trial's aim at infinity or the equator (Aim; infinity where not aimed).
        private LaneDoubles _aim;

        // The scalar loop's per-ray numbers for the common paths, held per lane here (Classify and CommitMarked update
        // them on whole packets; ToLane and FromLane copy them to and from a lane's LaneRay around its scalar code).
        // Modes are LaneMode's values, counts whole numbers, masks all bits or none.
        private LaneDoubles _active;
        private LaneDoubles _mode;
        private LaneDoubles _h;
        private LaneDoubles _hTaken;
        private LaneDoubles _limit;
        private LaneDoubles _evaluations;
        private LaneDoubles _accepted;
        private LaneDoubles _rejected;
        private LaneDoubles _mino;
        private LaneDoubles _maxProjection;
        private LaneDoubles _commit;

        // RayProgress's event thresholds, for EventFlags' tests on whole packets.
        private LaneDoubles _uHorizon;
        private LaneDoubles _notEquatorial;
        private LaneDoubles _throughPoles;
        private LaneDoubles _discEdges;
        private LaneConstants _constants;
        private LaneRays _lanes;
        private int _next;

        // The next rays' starts, prepared a packet at a time (PrepareStarts): the state's derivative and the first
        // step, as the scalar Begin and InitialStep give them, for the rays from _startFirst to _startFirst + _startCount - 1.
        private LaneState _startY;
        private LaneState _startDydt;
        private LaneDoubles _startH;
        private LaneDoubles _startTolerance;
        private LaneConstants _startConstants;
        private int _startFirst;
        private int _startCount;

        /// <summary>The scalar loop for every lane, its arithmetic and common paths in the packet's methods.</summary>
        /// <remarks>
        /// No lane operation of its own, and not inlined: inlined into its caller, a method this large took the JIT's
        /// inlining budget, and the lane operations were then calls (about 7 % of a frame's profile).
        /// </remarks>
        [MethodImpl(MethodImplOptions.NoInlining)]
        public void Run(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results)
        {
            // Each lane's tolerance is its own (_tolerance, as its ray's scalar StepControl has it); the step limits are
            // TraceSettings' for every ray.
            // EventFlags' disc-edge thresholds, the same divisions once a run.
            double uOuter = 1 / bounds.DiscOuter, uInner = 1 / bounds.DiscInner;
            int active = 0;
            for (int l = 0; l < Lanes; l++)
            {
                _lanes[l].Ray = -1;
                active += Fill(l, starts, bounds, settings, results) ? 1 : 0;
                FromLane(l);
            }

            while (active > 0)
            {
                // Each lane at the top of the scalar loop: the budget (its end is scalar), then TryAdvance's first try
                // (lanes refilled there too, unchecked, as the scalar loop's own).
                for (uint over = OverBudget(settings.MaxSteps); over != 0; over &= over - 1)
                {
                    int l = BitOperations.TrailingZeroCount(over);
                    ToLane(l);
                    Finish(l, UndeterminedReason.StepBudget, starts, bounds, settings, results, ref active);
                    FromLane(l);
                }

                // The trials that would reach infinity or the equator, aimed just past it (the scalar loop's Aim on the
                // lanes its first tests leave).
                for (uint nearing = BeginTrials(); nearing != 0; nearing &= nearing - 1)
                {
                    int l = BitOperations.TrailingZeroCount(nearing);
                    ref LaneRay lane = ref _lanes[l];
                    double aim = Aim(_y[KerrPhotonSystem.U][l], _y[KerrPhotonSystem.PU][l], _dydt[KerrPhotonSystem.PU][l], _y[KerrPhotonSystem.Chi][l], _y[KerrPhotonSystem.PChi][l], _dydt[KerrPhotonSystem.PChi][l], lane.Constants, lane.Progress.Equatorial, _hTry[l], out lane.AimedAt);
                    _aim[l] = aim;
                    _hTry[l] = Math.Min(_hTry[l], aim);
                }

                // Every lane steps from its committed state (_hTry: a trial, a step of event location, or the step to
                // the event; 0 for an empty lane).
                StepExact();
                uint special = Classify(uOuter, uInner);

                // The rest in the scalar loop's own code, on the lane's own fields.
                uint pending = 0;
                for (; special != 0; special &= special - 1)
                {
                    int l = BitOperations.TrailingZeroCount(special);
                    ToLane(l);
                    Resolve(l, starts, bounds, settings, results, ref active);
                    pending |= _lanes[l].Ray >= 0 && _lanes[l].EventPending ? 1u << l : 0;
                    _lanes[l].EventPending = false;
                    FromLane(l);
                }

                CommitMarked();

                for (; pending != 0; pending &= pending - 1)
                {
                    int l = BitOperations.TrailingZeroCount(pending);
                    ToLane(l);
                    HandleEvent(l, starts, bounds, settings, results, ref active);
                    FromLane(l);
                }
            }
        }

        /// <summary>The scalar loop's own code for a lane the packet could not classify (its fields copied in).</summary>
        private void Resolve(int l, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, ref int active)
        {
            ref LaneRay lane = ref _lanes[l];
            if (lane.Mode == LaneMode.Locating)
            {
                LocateStep(l, bounds, lane.Progress.Tolerance);
                return;
            }

            if (lane.Mode == LaneMode.Final)
            {
                // The scalar loop's StepExact(tEvent), then Commit, then OnEvent (after the packet's commit).
                lane.HTaken = lane.TEvent;
                lane.Mode = LaneMode.Idle;
                lane.Commit = true;
                lane.EventPending = true;
                return;
            }

            double err = _error[l];
            if (err <= 1.0)
            {
                // TryAdvance's acceptance, then Advance's turning-point check, then the event flags.
                double hTry = lane.HTry;
                // StepControl.Growth, with the root (where the clamp does not decide) from the packet's.
                double root = StepControl.RootNeeded(err) ? _growth[l] : double.NaN;
                double growth = StepControl.Growth(err, root);
                if (_predictive[l] != 0)
                {
                    growth = StepControl.PredictiveGrowth(growth, hTry, _hAccepted[l], _root[l], _rootAccepted[l]);
                    _hAccepted[l] = hTry;
                    _rootAccepted[l] = _root[l];
                }

                lane.H = hTry * growth;
                lane.HTaken = hTry;
                lane.Mode = LaneMode.Idle;
                if (_yNew[KerrPhotonSystem.Chi][l] < 0 && !lane.Progress.ThroughPoles)
                {
                    lane.Progress.ExtraRejections++;
                    lane.H = hTry * 0.25;
                    if (lane.H < TraceSettings.MinStep)
                    {
                        Finish(l, UndeterminedReason.StepUnderflow, starts, bounds, settings, results, ref active);
                    }

                    return;
                }

                var flags = new EventFlags(_y[KerrPhotonSystem.U][l], _yNew[KerrPhotonSystem.U][l], _yNew[KerrPhotonSystem.Chi][l], lane.Progress, bounds);
                if (!flags.Any)
                {
                    lane.Commit = true;
                    return;
                }

                // FirstEvent, its Locate steps taken in the packet with the other lanes' steps.
                lane.Flags = flags;
                for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
                {
                    lane.Trial[i] = _yNew[i][l];
                }

                lane.Candidates = flags.Candidates;
                lane.Aimed = hTry == _aim[l] ? lane.AimedAt : EventKind.None;
                lane.Kind = EventKind.None;
                lane.TEvent = double.PositiveInfinity;
                lane.InProposal = false;
                NextCandidate(l, bounds, lane.Progress.Tolerance);
                return;
            }

            lane.Rejected++;
            double shrink = double.IsFinite(err) ? StepControl.Safety / Math.Sqrt(Math.Sqrt(err)) : StepControl.MaxShrink;
            lane.HTry *= Math.Max(StepControl.MaxShrink, shrink);
            if (!(lane.HTry >= TraceSettings.MinStep))
            {
                lane.H = lane.HTry;
                lane.Mode = LaneMode.Idle;
                Finish(l, UndeterminedReason.StepUnderflow, starts, bounds, settings, results, ref active);
            }
        }

        /// <summary>The idle lanes whose ray has taken its budget of steps.</summary>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private uint OverBudget(int maxSteps)
        {
            TLanes idle = Load<TLanes>(ref _active) & TLanes.Equal(Load<TLanes>(ref _mode), V((int)LaneMode.Idle));
            return TLanes.Bits(idle & TLanes.LessOrEqual(V(maxSteps), Load<TLanes>(ref _accepted)));
        }

        /// <summary>
        /// TryAdvance's first try for every idle lane: the next step within the ray's cap and the largest, not aimed yet.
        /// </summary>
        /// <returns>
        /// The idle lanes that pass <see cref="EscapeAim"/>'s or <see cref="CrossingAim"/>'s first test (moving toward
        /// infinity or the equator, its linear estimate of the time to it below AimWindow trials).
        /// </returns>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private uint BeginTrials()
        {
            TLanes mode = Load<TLanes>(ref _mode);
            TLanes idle = Load<TLanes>(ref _active) & TLanes.Equal(mode, V((int)LaneMode.Idle));
            TLanes h = TLanes.Min(Load<TLanes>(ref _h), Load<TLanes>(ref _limit));
            Store(TLanes.Select(idle, h, Load<TLanes>(ref _hTry)), ref _hTry);
            Store(TLanes.Select(idle, V((int)LaneMode.Trying), mode), ref _mode);
            Store(TLanes.Select(idle, V(double.PositiveInfinity), Load<TLanes>(ref _aim)), ref _aim);
            TLanes u = Load<TLanes>(ref _y[KerrPhotonSystem.U]), pu = Load<TLanes>(ref _y[KerrPhotonSystem.PU]);
            TLanes psi = Load<TLanes>(ref _y[KerrPhotonSystem.Chi]) - V(HalfPi), pChi = Load<TLanes>(ref _y[KerrPhotonSystem.PChi]);
            TLanes escaping = TLanes.Greater(u, V(0)) & TLanes.Less(pu, V(0)) & TLanes.Less(u + ((V(AimWindow) * h) * pu), V(0));
            TLanes crossing = Load<TLanes>(ref _notEquatorial) & TLanes.Greater(pChi, V(0)) & TLanes.Less(psi, V(0)) & TLanes.Greater(psi + ((V(AimWindow) * h) * pChi), V(0));
            return TLanes.Bits(idle & (escaping | crossing));
        }

        /// <summary>
        /// The common outcomes of the trials, on whole packets, with the scalar code's operations: an accepted trial with
        /// no skipped turning point and no event (EventFlags' tests as masks) takes StepControl.Growth's next step and
        /// is marked for commit; a rejected one takes TryAdvance's shrunken retry, unless that is below the least step.
        /// </summary>
        /// <returns>The lanes left to the scalar code: every other live one.</returns>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private uint Classify(double uOuter, double uInner)
        {
            TLanes live = Load<TLanes>(ref _active);
            Store(Load<TLanes>(ref _evaluations) + TLanes.Select(live, V(5), V(0)), ref _evaluations);
            TLanes err = Load<TLanes>(ref _error), h = Load<TLanes>(ref _hTry);
            TLanes trying = live & TLanes.Equal(Load<TLanes>(ref _mode), V((int)LaneMode.Trying));
            TLanes acceptable = TLanes.LessOrEqual(err, V(1));

            // Growth: err <= FullGrowthError ? MaxGrowth : err >= NoGrowthError ? 1 : Min(MaxGrowth, Max(1, root)).
            TLanes clamped = TLanes.Min(V(StepControl.MaxGrowth), TLanes.Max(V(1), Load<TLanes>(ref _growth)));
            TLanes growth = TLanes.Select(TLanes.LessOrEqual(err, V(StepControl.FullGrowthError)), V(StepControl.MaxGrowth), TLanes.Select(TLanes.Less(err, V(StepControl.NoGrowthError)), clamped, V(1)));

            // StepControl.PredictiveGrowth for the lanes that have it, from the roots Proposal took.
            TLanes hPrevious = Load<TLanes>(ref _hAccepted), rootPrevious = Load<TLanes>(ref _rootAccepted), root = Load<TLanes>(ref _root);
            TLanes predicting = Load<TLanes>(ref _predictive) & TLanes.Greater(hPrevious, V(0)) & TLanes.Greater(root, V(0)) & TLanes.Greater(rootPrevious, V(0));
            if (!TLanes.All(~(predicting & trying & acceptable)))
            {
                TLanes predicted = (V(StepControl.Safety) * (h * (root * root))) / (hPrevious * rootPrevious);
                growth = TLanes.Select(predicting, TLanes.Max(V(StepControl.MinPredictiveGrowth), TLanes.Min(growth, predicted)), growth);
            }

            TLanes u0 = Load<TLanes>(ref _y[KerrPhotonSystem.U]), u1 = Load<TLanes>(ref _yNew[KerrPhotonSystem.U]), chi1 = Load<TLanes>(ref _yNew[KerrPhotonSystem.Chi]);
            TLanes throughPoles = Load<TLanes>(ref _throughPoles);
            TLanes pastPole = TLanes.Less(chi1, V(0));
            TLanes outer = TLanes.Less(u0, V(uOuter)) & TLanes.LessOrEqual(V(uOuter), u1);
            TLanes inner = TLanes.Greater(u0, V(uInner)) & TLanes.LessOrEqual(u1, V(uInner));
            TLanes events = TLanes.LessOrEqual(u1, V(0))
                | TLanes.LessOrEqual(Load<TLanes>(ref _uHorizon), u1)
                | (Load<TLanes>(ref _notEquatorial) & TLanes.LessOrEqual(V(HalfPi), chi1))
                | (throughPoles & pastPole)
                | (Load<TLanes>(ref _discEdges) & (outer | inner));
            TLanes accept = trying & acceptable & ~(pastPole & ~throughPoles) & ~events;

            // The shrink: Safety / err^(1/4) where err is finite, else the most allowed.
            TLanes shrink = TLanes.Select(IsFinite(err), V(StepControl.Safety) / TLanes.Sqrt(TLanes.Sqrt(err)), V(StepControl.MaxShrink));
            TLanes retry = h * TLanes.Max(V(StepControl.MaxShrink), shrink);
            TLanes reject = trying & ~acceptable & TLanes.LessOrEqual(V(TraceSettings.MinStep), retry);

            Store(TLanes.Select(accept, h * growth, Load<TLanes>(ref _h)), ref _h);
            Store(TLanes.Select(accept, h, Load<TLanes>(ref _hTaken)), ref _hTaken);
            Store(TLanes.Select(accept, h, hPrevious), ref _hAccepted);
            Store(TLanes.Select(accept, root, rootPrevious), ref _rootAccepted);
            Store(TLanes.Select(accept, V((int)LaneMode.Idle), Load<TLanes>(ref _mode)), ref _mode);
            Store(accept, ref _commit);
            Store(Load<TLanes>(ref _rejected) + TLanes.Select(reject, V(1), V(0)), ref _rejected);
            Store(TLanes.Select(reject, retry, h), ref _hTry);
            return TLanes.Bits(live & ~(accept | reject));
        }

        /// <summary>Copies a lane's vector-held fields to its scalar ones, before the scalar code runs on it.</summary>
        private void ToLane(int l)
        {
            ref LaneRay lane = ref _lanes[l];
            lane.H = _h[l];
            lane.HTry = _hTry[l];
            lane.HTaken = _hTaken[l];
            lane.Mode = (LaneMode)(int)_mode[l];
            lane.Evaluations = (long)_evaluations[l];
            lane.Accepted = (int)_accepted[l];
            lane.Rejected = (int)_rejected[l];
            lane.Progress.Mino = _mino[l];
            lane.MaxProjection = _maxProjection[l];
        }

        /// <summary>
        /// Copies a lane's scalar fields back to the vectors after the scalar code ran on it (or filled it), with the
        /// step it takes next (the trial's, the search's or the step to the event; 0 for an empty lane) and its commit.
        /// </summary>
        private void FromLane(int l)
        {
            ref LaneRay lane = ref _lanes[l];
            _active[l] = lane.Ray >= 0 ? AllBits : 0;
            _h[l] = lane.H;
            _hTry[l] = lane.Ray < 0 ? 0 : lane.Mode switch
            {
                LaneMode.Locating => lane.Search.T,
                LaneMode.Final => lane.TEvent,
                _ => lane.HTry,
            };
            _hTaken[l] = lane.HTaken;
            _mode[l] = (int)lane.Mode;
            _evaluations[l] = lane.Evaluations;
            _accepted[l] = lane.Accepted;
            _rejected[l] = lane.Rejected;
            _mino[l] = lane.Progress.Mino;
            _maxProjection[l] = lane.MaxProjection;
            _limit[l] = Math.Min(lane.StepCap, TraceSettings.MaxStep);
            _commit[l] = lane.Commit ? AllBits : 0;
            lane.Commit = false;
        }

        /// <summary>
        /// FirstEvent's loop over the flagged events, from the lane's next candidate: starts Locate on the next flagged
        /// one (leaving the lane to step to its first t), or, when none is left, commits the first event found if the
        /// proposal holds it, else sets up the step to it (or, as the scalar loop does when no located time is finite,
        /// marks the proposal for commit).
        /// </summary>
        private void NextCandidate(int l, in TraceBounds bounds, double tolerance)
        {
            ref LaneRay lane = ref _lanes[l];
            while (lane.Candidates != 0)
            {
                (EventCoordinate coordinate, double target, EventKind kind) = Candidate(BitOperations.TrailingZeroCount(lane.Candidates), lane.Flags);
                lane.Candidates &= lane.Candidates - 1;
                if (kind == lane.Aimed && AimedEvent(l, coordinate, target, bounds, tolerance, out double tAimed))
                {
                    Consider(tAimed, true, kind, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
                    continue;
                }

                // Locate's start, from the trial step's two ends.
                int x = coordinate.Coordinate, p = coordinate.Momentum;
                if (lane.Search.Begin(_y[x][l] - target, lane.Trial[x] - target, _y[p][l], lane.Trial[p], lane.HTaken, tolerance, out double t))
                {
                    Consider(t, false, kind, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
                    continue;
                }

                lane.Locating = kind;
                lane.X = x;
                lane.P = p;
                lane.Target = target;
                lane.Mode = LaneMode.Locating;
                return;
            }

            if (lane.Kind == EventKind.None)
            {
                // As the scalar loop does when no located time is finite (a NaN step): commit and go on.
                lane.Mode = LaneMode.Idle;
                lane.Commit = true;
                return;
            }

            if (lane.InProposal)
            {
                // The scalar loop's Commit and OnEvent, with no step to the event: the search's last step was it.
                lane.HTaken = lane.TEvent;
                lane.Mode = LaneMode.Idle;
                lane.Commit = true;
                lane.EventPending = true;
                return;
            }

            lane.Mode = LaneMode.Final;
        }

        /// <summary>The scalar FirstEvent's <see cref="RayTracer.AimedEvent"/>, on the lane's numbers (f at the trial's end as Resolve kept it).</summary>
        private bool AimedEvent(int l, EventCoordinate coordinate, double target, in TraceBounds bounds, double tolerance, out double t)
        {
            ref LaneRay lane = ref _lanes[l];
            KerrState y0 = default, f0 = default, f = default;
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                y0[i] = _y[i][l];
                f0[i] = _dydt[i][l];
            }

            new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(lane.Trial, ref f);
            lane.Evaluations++;
            int x = coordinate.Coordinate, p = coordinate.Momentum;
            double delta = -(lane.Trial[x] - target) / lane.Trial[p];
            t = lane.HTaken + delta;
            if (!EulerFinish(y0, f0, lane.Trial, f, p, lane.HTaken, delta, tolerance, out KerrState located))
            {
                return false;
            }

            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                _yNew[i][l] = located[i];
            }

            return true;
        }

        /// <summary>Locate's iteration after the lane's step to its t; then, once located, the next candidate.</summary>
        private void LocateStep(int l, in TraceBounds bounds, double tolerance)
        {
            ref LaneRay lane = ref _lanes[l];
            double tStep = lane.Search.T;
            if (lane.Search.Next(_yNew[lane.X][l] - lane.Target, _yNew[lane.P][l], out double t))
            {
                Consider(t, true, lane.Locating, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
                NextCandidate(l, bounds, tolerance);
                return;
            }

            if (lane.Search.Newton)
            {
                // Locate's Euler finish, on the lane's numbers as the scalar loop has them.
                KerrState y0 = default, f0 = default, y = default, f = default;
                for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
                {
                    y0[i] = _y[i][l];
                    f0[i] = _dydt[i][l];
                    y[i] = _yNew[i][l];
                }

                new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(y, ref f);
                lane.Evaluations++;
                if (EulerFinish(y0, f0, y, f, lane.P, tStep, t - tStep, tolerance, out KerrState located))
                {
                    for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
                    {
                        _yNew[i][l] = located[i];
                    }

                    Consider(t, true, lane.Locating, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
                    NextCandidate(l, bounds, tolerance);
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
                if (index >= _startFirst + _startCount)
                {
                    PrepareStarts(index, starts, bounds, settings);
                }

                int k = index - _startFirst;
                RayStart start = ThroughThePole(starts[index], out double poleTurn);
                var ray = new RayProgress(start, bounds, poleTurn, _startTolerance[k]);
                if (ray.Equatorial && bounds.HasDisc && bounds.InDisc(1 / start.State[KerrPhotonSystem.U]))
                {
                    var integrator = Begin(start, bounds, ray.Tolerance);
                    results[index] = ray.Finish(ref integrator, RayOutcome.Disc, HalfPi, 0, start.Distance);
                    continue;
                }

                ref LaneRay lane = ref _lanes[l];
                lane = new LaneRay
                {
                    Ray = index,
                    Progress = ray,
                    Constants = start.Constants,
                    H = _startH[k],
                    StepCap = start.Constants.MinoPolarPeriod() / 8,

                    // Begin's evaluation and InitialStep's; no step yet.
                    Evaluations = 2,
                };
                for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
                {
                    _y[i][l] = _startY[i][k];
                    _dydt[i][l] = _startDydt[i][k];
                }

                SetConstants(ref _constants, l, start.Constants, bounds.Metric);
                _tolerance[l] = ray.Tolerance;
                _uHorizon[l] = ray.UHorizon;
                _notEquatorial[l] = ray.Equatorial ? 0 : AllBits;
                _throughPoles[l] = ray.ThroughPoles ? AllBits : 0;
                _discEdges[l] = ray.Equatorial && bounds.HasDisc ? AllBits : 0;
                _predictive[l] = StaysOutside(start) ? AllBits : 0;
                _hAccepted[l] = 0;
                _rootAccepted[l] = 0;
                return true;
            }

            _lanes[l].Ray = -1;
            return false;
        }

        private static void SetConstants(ref LaneConstants constants, int l, in PhotonConstants c, in KerrMetric metric)
        {
            // As KerrPhotonSystem's constructor derives them.
            constants.A[l] = c.Spin;
            constants.Lambda[l] = c.Lambda;
            constants.ALambda[l] = c.Spin * c.Lambda;
            constants.C1[l] = c.U2;
            constants.C2[l] = 1.5 * c.U3;
            constants.C3[l] = 2 * c.U4;
            constants.MetricA2[l] = metric.A2;
            constants.A2[l] = c.A2;
            constants.Lambda2[l] = c.Lambda2;
            constants.Eta[l] = c.Eta;
            constants.U2[l] = c.U2;
            constants.U3[l] = c.U3;
            constants.U4[l] = c.U4;
            constants.PolarMomentumBound[l] = c.PolarMomentumBound;
        }

        /// <summary>
        /// The starts of the rays from <paramref name="first"/> on, a packet of them at once: the scalar Begin's
        /// derivative and <see cref="CashKarpIntegrator{TSystem, TState}.InitialStep"/>, in its operations and order.
        /// A lane whose root lies outside the fixed root's range (none a camera starts) takes the scalar code's own.
        /// </summary>
        /// <remarks>One ray at a time, a ray's start was about a sixteenth of a packet's time at the frame's tolerance.</remarks>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private void PrepareStarts(int first, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings)
        {
            _startFirst = first;
            _startCount = Math.Min(Lanes, starts.Length - first);
            for (int k = 0; k < Lanes; k++)
            {
                // Lanes past the last ray repeat the first, so that every lane holds numbers a ray has.
                int index = k < _startCount ? first + k : first;
                RayStart start = ThroughThePole(starts[index], out _);
                for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
                {
                    _startY[i][k] = start.State[i];
                }

                double tolerance = settings.ToleranceFor(starts[index]);
                if (!(tolerance > 0 && double.IsFinite(tolerance)))
                {
                    // StepControl's own check, so that a bad tolerance throws as it does one ray at a time.
                    _ = new StepControl(tolerance, tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
                }

                _startTolerance[k] = tolerance;
                SetConstants(ref _startConstants, k, start.Constants, bounds.Metric);
            }

            var c = new VectorConstants<TLanes>(ref _startConstants);
            TLanes y0 = Load<TLanes>(ref _startY[0]), y1 = Load<TLanes>(ref _startY[1]), y2 = Load<TLanes>(ref _startY[2]), y3 = Load<TLanes>(ref _startY[3]), y4 = Load<TLanes>(ref _startY[4]);
            Evaluate(c, y0, y1, y2, y3, out TLanes f1, out TLanes f3, out TLanes f4);
            TLanes f0 = y1, f2 = y3;
            StoreStage(ref _startDydt, f0, f1, f2, f3, f4);

            // InitialStep: d0 and d1 from the state and its derivative, scaled as the step control scales.
            TLanes tol = Load<TLanes>(ref _startTolerance);
            TLanes d0 = V(0), d1 = V(0);
            FirstScales(ref d0, ref d1, y0, f0, tol);
            FirstScales(ref d0, ref d1, y1, f1, tol);
            FirstScales(ref d0, ref d1, y2, f2, tol);
            FirstScales(ref d0, ref d1, y3, f3, tol);
            FirstScales(ref d0, ref d1, y4, f4, tol);
            TLanes h0 = TLanes.Select(TLanes.Less(d0, V(1e-5)) | TLanes.Less(d1, V(1e-5)), V(1e-6), (V(0.01) * d0) / d1);
            h0 = TLanes.Min(h0, V(TraceSettings.MaxStep));

            // The explicit Euler step's derivative, and d2 from its change.
            TLanes g0 = y1 + (h0 * f1), g2 = y3 + (h0 * f3);
            Evaluate(c, y0 + (h0 * f0), g0, y2 + (h0 * f2), g2, out TLanes g1, out TLanes g3, out TLanes g4);
            TLanes d2 = V(0);
            d2 = TLanes.Max(d2, TLanes.Abs(g0 - f0) / (tol + (tol * TLanes.Abs(y0))));
            d2 = TLanes.Max(d2, TLanes.Abs(g1 - f1) / (tol + (tol * TLanes.Abs(y1))));
            d2 = TLanes.Max(d2, TLanes.Abs(g2 - f2) / (tol + (tol * TLanes.Abs(y2))));
            d2 = TLanes.Max(d2, TLanes.Abs(g3 - f3) / (tol + (tol * TLanes.Abs(y3))));
            d2 = TLanes.Max(d2, TLanes.Abs(g4 - f4) / (tol + (tol * TLanes.Abs(y4))));
            d2 /= h0;
            TLanes dMax = TLanes.Max(d1, d2);
            TLanes x = V(0.01) / dMax;
            TLanes tiny = TLanes.LessOrEqual(dMax, V(1e-15));
            TLanes fixedRange = TLanes.LessOrEqual(V(DetMath.FixedRootLeast), x) & TLanes.LessOrEqual(x, V(DetMath.FixedRootMost));
            TLanes h1 = TLanes.Select(tiny, TLanes.Max(V(1e-6), h0 * V(1e-3)), V(1) / DetMath.InverseFifthRootFixed(TLanes.Select(fixedRange, x, V(1))));
            TLanes h = TLanes.Min(V(100) * h0, h1);

            // Math.Clamp(h, MinStep, MaxStep).
            h = TLanes.Select(TLanes.Less(h, V(TraceSettings.MinStep)), V(TraceSettings.MinStep), TLanes.Select(TLanes.Greater(h, V(TraceSettings.MaxStep)), V(TraceSettings.MaxStep), h));
            Store(h, ref _startH);
            for (uint other = TLanes.Bits(~(tiny | fixedRange)); other != 0; other &= other - 1)
            {
                int k = BitOperations.TrailingZeroCount(other);
                if (k < _startCount)
                {
                    var integrator = Begin(ThroughThePole(starts[first + k], out _), bounds, _startTolerance[k]);
                    _startH[k] = integrator.InitialStep();
                }
            }
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void FirstScales(ref TLanes d0, ref TLanes d1, TLanes y, TLanes dydt, TLanes tolerance)
        {
            TLanes scale = tolerance + (tolerance * TLanes.Abs(y));
            d0 = TLanes.Max(d0, TLanes.Abs(y) / scale);
            d1 = TLanes.Max(d1, TLanes.Abs(dydt) / scale);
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
        private readonly CashKarpIntegrator<KerrPhotonSystem, KerrState> Resume(int l, in TraceBounds bounds)
        {
            ref readonly LaneRay lane = ref _lanes[l];
            var system = new KerrPhotonSystem(lane.Constants, bounds.Metric);
            var control = new StepControl(lane.Progress.Tolerance, lane.Progress.Tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
            var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(system, control);
            KerrState y = default, dydt = default, proposed = default;
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                y[i] = _y[i][l];
                dydt[i] = _dydt[i][l];
                proposed[i] = _yNew[i][l];
            }

            integrator.Restore(y, dydt, proposed, lane.Evaluations, lane.Accepted, lane.Rejected, lane.MaxProjection, (_hAccepted[l], _rootAccepted[l]));
            integrator.Predictive = _predictive[l] != 0;
            return integrator;
        }

        /// <summary>The scalar loop's last part of an event step, for a lane whose step to its event is committed: the event itself.</summary>
        private void HandleEvent(int l, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, ref int active)
        {
            ref LaneRay lane = ref _lanes[l];
            KerrState y = default;
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                y[i] = _y[i][l];
            }

            // OnEvent's commonest cases on the lane's own state and counts, with no integrator resumed: an event that
            // ends the ray, and an equator crossing off the disc (then f there, as Refresh evaluates it).
            if (Ending(lane.Kind, lane.Progress, bounds, y) is (RayOutcome, double, double, double) end)
            {
                results[lane.Ray] = lane.Progress.Finish(end.Outcome, end.Theta, end.Phi, end.R, lane.Accepted, lane.Rejected, lane.Evaluations, lane.MaxProjection);
                if (!Fill(l, starts, bounds, settings, results))
                {
                    active--;
                }

                return;
            }

            if (lane.Kind == EventKind.Equator && !(bounds.HasDisc && bounds.InDisc(1 / y[KerrPhotonSystem.U])))
            {
                KerrState dydt = default;
                CrossEquator(ref lane.Progress, ref y);
                new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(y, ref dydt);
                lane.Evaluations++;
                Put(l, y, dydt);
                return;
            }

            var integrator = Resume(l, bounds);
            NoRayObserver none = default;
            RayResult? result = OnEvent(ref integrator, ref lane.Progress, ref none, bounds, lane.Kind);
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
            var integrator = Resume(l, bounds);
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
        /// <remarks>
        /// One method per stage, each reading its inputs from the packet: so every one stays small enough for the JIT
        /// to inline all of its lane operations (one method for all six stages made it give up and call them).
        /// </remarks>
        private void StepExact()
        {
            var c = new VectorConstants<TLanes>(ref _constants);
            Stage2(c);
            Stage(c, StageRow3, ref _k[1]);
            Stage(c, StageRow4, ref _k[2]);
            Stage(c, StageRow5, ref _k[3]);
            Stage(c, StageRow6, ref _k[4]);
            Proposal();
        }

        /// <summary>The second stage: y + (h a21) k1, with h a21 rounded first, as the scalar step has it.</summary>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private void Stage2(VectorConstants<TLanes> c)
        {
            TLanes hA21 = Load<TLanes>(ref _hTry) * V(CA.A21);
            TLanes pu = Load<TLanes>(ref _y[1]) + (hA21 * Load<TLanes>(ref _dydt[1]));
            TLanes pChi = Load<TLanes>(ref _y[3]) + (hA21 * Load<TLanes>(ref _dydt[3]));
            Evaluate(
                c,
                Load<TLanes>(ref _y[0]) + (hA21 * Load<TLanes>(ref _dydt[0])),
                pu,
                Load<TLanes>(ref _y[2]) + (hA21 * Load<TLanes>(ref _dydt[2])),
                pChi,
                out TLanes k1,
                out TLanes k3,
                out TLanes k4);
            StoreStage(ref _k[0], pu, k1, pChi, k3, k4);
        }

        /// <summary>
        /// Stages 3 to 6 from their row of the tableau: y + h (((a1 k1 + a2 k2) + a3 k3) + ...), summed left to right
        /// as the scalar step sums them.
        /// </summary>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private void Stage(VectorConstants<TLanes> c, ReadOnlySpan<double> row, ref LaneState k)
        {
            TLanes h = Load<TLanes>(ref _hTry);
            TLanes pu = StageInput(1, row, h), pChi = StageInput(3, row, h);
            Evaluate(c, StageInput(0, row, h), pu, StageInput(2, row, h), pChi, out TLanes k1, out TLanes k3, out TLanes k4);
            StoreStage(ref k, pu, k1, pChi, k3, k4);
        }

        /// <summary>One component of a stage's input; phi (component 4) is not an input of the equations.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private TLanes StageInput(int i, ReadOnlySpan<double> row, TLanes h)
        {
            TLanes sum = V(row[0]) * Load<TLanes>(ref _dydt[i]);
            for (int j = 1; j < row.Length; j++)
            {
                sum += V(row[j]) * Load<TLanes>(ref _k[j - 1][i]);
            }

            return Load<TLanes>(ref _y[i]) + (h * sum);
        }

        /// <summary>The fifth-order proposal, the error norm and the growth root, from the six stages.</summary>
        /// <remarks>Phi is not an input of the equations: its stage values are used only here, as in the scalar step.</remarks>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private void Proposal()
        {
            TLanes h = Load<TLanes>(ref _hTry);
            TLanes norm = TLanes.Create(0);
            // Each lane's own tolerance, absolute and relative alike, as its ray's scalar StepControl has it.
            TLanes absolute = Load<TLanes>(ref _tolerance), relative = absolute;
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                // KerrPhotonSystem.Threshold: p_chi's bound, 0 for the others (max(x, 0) is x for the |y| here, NaN kept).
                TLanes threshold = i == KerrPhotonSystem.PChi ? Load<TLanes>(ref _constants.PolarMomentumBound) : V(0);
                Component(ref _yNew[i], ref norm, h, Load<TLanes>(ref _y[i]), Load<TLanes>(ref _dydt[i]), Load<TLanes>(ref _k[1][i]), Load<TLanes>(ref _k[2][i]), Load<TLanes>(ref _k[3][i]), Load<TLanes>(ref _k[4][i]), absolute, relative, threshold);
            }

            norm = TLanes.Select(TLanes.IsNaN(norm), V(double.PositiveInfinity), norm);
            Store(norm, ref _error);

            // TryAdvance's growth factor, Safety * err^(-1/5), for the lanes where StepControl.Growth takes the root
            // (read only for those; the others take the root of 1, to stay in the root's range).
            TLanes band = TLanes.Greater(norm, V(StepControl.FullGrowthError)) & TLanes.Less(norm, V(StepControl.NoGrowthError)); // RootNeeded
            // StepControl.PredictiveRoot for the predictive lanes that may be accepted (the same root where both take it).
            TLanes predictive = Load<TLanes>(ref _predictive) & TLanes.LessOrEqual(V(DetMath.FixedRootLeast), norm) & TLanes.LessOrEqual(norm, V(1));
            TLanes rooted = band | predictive;
            if (!TLanes.All(~rooted))
            {
                TLanes root = DetMath.InverseFifthRootFixed(TLanes.Select(rooted, norm, V(1)));
                Store(V(StepControl.Safety) * root, ref _growth);
                Store(TLanes.Select(predictive, root, V(0)), ref _root);
            }
            else
            {
                Store(V(0), ref _root);
            }
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void StoreStage(ref LaneState k, TLanes k0, TLanes k1, TLanes k2, TLanes k3, TLanes k4)
        {
            Store(k0, ref k[0]);
            Store(k1, ref k[1]);
            Store(k2, ref k[2]);
            Store(k3, ref k[3]);
            Store(k4, ref k[4]);
        }

        /// <summary>One component's fifth-order proposal and its share of the error norm, in the scalar order.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Component(ref LaneDoubles proposed, ref TLanes norm, TLanes h, TLanes y, TLanes k1, TLanes k3, TLanes k4, TLanes k5, TLanes k6, TLanes absolute, TLanes relative, TLanes threshold)
        {
            TLanes yNew = y + (h * ((((V(CA.B1) * k1) + (V(CA.B3) * k3)) + (V(CA.B4) * k4)) + (V(CA.B6) * k6)));
            TLanes err = h * (((((V(CA.E1) * k1) + (V(CA.E3) * k3)) + (V(CA.E4) * k4)) + (V(CA.E5) * k5)) + (V(CA.E6) * k6));
            TLanes scale = absolute + (relative * TLanes.Max(TLanes.Max(TLanes.Abs(y), TLanes.Abs(yNew)), threshold));
            norm = TLanes.Max(norm, TLanes.Abs(err) / scale);
            Store(yNew, ref proposed);
        }

        /// <summary>
        /// <see cref="CashKarpIntegrator{TSystem, TState}.Commit"/> for the lanes marked: project the proposal, make it
        /// the state, evaluate its derivative. Unmarked lanes keep their state.
        /// </summary>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private void CommitMarked()
        {
            if (TLanes.All(~Load<TLanes>(ref _commit)))
            {
                return;
            }

            var c = new VectorConstants<TLanes>(ref _constants);
            TLanes u = Load<TLanes>(ref _yNew[0]), pu = Load<TLanes>(ref _yNew[1]), chi = Load<TLanes>(ref _yNew[2]), pChi = Load<TLanes>(ref _yNew[3]), phi = Load<TLanes>(ref _yNew[4]);
            Project(c, ref u, ref pu, ref chi, ref pChi, out TLanes projection);
            Evaluate(c, u, pu, chi, pChi, out TLanes d1, out TLanes d3, out TLanes d4);
            TLanes d0 = pu, d2 = pChi;
            TLanes m = Load<TLanes>(ref _commit);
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

            // The scalar Commit's bookkeeping and the loop's Mino, in its order.
            Blend(ref _maxProjection, m, TLanes.Max(Load<TLanes>(ref _maxProjection), projection));
            Blend(ref _evaluations, m, Load<TLanes>(ref _evaluations) + V(1));
            Blend(ref _accepted, m, Load<TLanes>(ref _accepted) + V(1));
            Blend(ref _mino, m, Load<TLanes>(ref _mino) + Load<TLanes>(ref _hTaken));
            Store(V(0), ref _commit);
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static void Blend(ref LaneDoubles lanes, TLanes mask, TLanes value) =>
            Store(TLanes.Select(mask, value, Load<TLanes>(ref lanes)), ref lanes);

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static TLanes V(double x) => TLanes.Create(x);

        /// <summary>
        /// <see cref="KerrPhotonSystem.Evaluate"/> on every lane, but for du = p_u and dchi = p_chi, which the caller
        /// has (phi is not an input).
        /// </summary>
        /// <remarks>
        /// The lanes go in by reference, as into <see cref="DetMath.SinCos{TLanes}(in TLanes, out TLanes, out TLanes)"/>,
        /// and the two copies are left to the caller, whose values are in registers: a struct copied here is copied in
        /// 32-byte pieces that the caller's 64-byte loads cannot be forwarded from.
        /// </remarks>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private static void Evaluate(VectorConstants<TLanes> c, in TLanes u, in TLanes pu, in TLanes chi, in TLanes pChi, out TLanes dpu, out TLanes dpChi, out TLanes dphi)
        {
            // The sine inlined where the JIT's inlining budget holds it with the rest (two registers a lane operation);
            // with four, the evaluation's own lane operations became calls (half the speed), so those call it.
            TLanes sin, cos;
            if (typeof(TLanes) == typeof(Lanes512))
            {
                DetMath.SinCosInline(chi, out sin, out cos);
            }
            else
            {
                DetMath.SinCos(chi, out sin, out cos);
            }

            TLanes inverseSin = TLanes.Create(1) / sin;
            TLanes inverseSin2 = inverseSin * inverseSin;
            TLanes deltaOverR2 = (TLanes.Create(1) - (V(2) * u)) + ((c.MetricA2 * u) * u);
            dpu = u * (c.C1 + (u * (c.C2 + (u * c.C3))));
            dpChi = PolarForce(c, sin, cos, inverseSin, inverseSin2);
            TLanes lambdaTwist = TLanes.Select(c.LambdaZero, TLanes.Create(0), c.Lambda * inverseSin2);
            dphi = ((((c.A * u) * (V(2) - (c.ALambda * u))) / deltaOverR2)) + lambdaTwist;
        }

        /// <summary><see cref="PhotonConstants.PolarForce"/> on every lane.</summary>
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static TLanes PolarForce(VectorConstants<TLanes> c, TLanes sin, TLanes cos, TLanes inverseSin, TLanes inverseSin2)
        {
            TLanes lambdaForce = TLanes.Select(c.Lambda2Zero, TLanes.Create(0), ((c.Lambda2 * cos) * inverseSin2) * inverseSin);
            return (((-c.A2) * sin) * cos) + lambdaForce;
        }

        /// <summary><see cref="KerrPhotonSystem.Project"/> on every lane.</summary>
        [MethodImpl(MethodImplOptions.NoInlining)]
        private static void Project(VectorConstants<TLanes> c, ref TLanes u, ref TLanes pu, ref TLanes chi, ref TLanes pChi, out TLanes projection)
        {
            TLanes u2 = u * u;
            TLanes potential = TLanes.Create(1) + (u2 * (c.U2 + (u * (c.U3 + (u * c.U4)))));
            TLanes g = (pu * pu) - potential;
            TLanes dU = u * ((V(2) * c.U2) + (u * ((V(3) * c.U3) + ((V(4) * c.U4) * u))));
            TLanes norm2 = (dU * dU) + ((V(4) * pu) * pu);
            TLanes radial = TLanes.Greater(norm2, TLanes.Create(0)) & IsFinite(g);
            TLanes k = g / norm2;
            TLanes uNew = u + (k * dU);
            TLanes puNew = pu - ((V(2) * k) * pu);
            u = TLanes.Select(radial, uNew, u);
            pu = TLanes.Select(radial, puNew, pu);

            DetMath.SinCos(chi, out TLanes sin, out TLanes cos);
            TLanes inverseSin = TLanes.Create(1) / sin;
            TLanes inverseSin2 = inverseSin * inverseSin;
            TLanes c2 = cos * cos;
            TLanes lambdaTerm = TLanes.Select(c.Lambda2Zero, TLanes.Create(0), (c.Lambda2 * c2) * inverseSin2);
            TLanes theta = (c.Eta + (c.A2 * c2)) - lambdaTerm;
            TLanes dTheta = V(2) * PolarForce(c, sin, cos, inverseSin, inverseSin2);
            TLanes gPolar = (pChi * pChi) - theta;
            TLanes normPolar2 = (dTheta * dTheta) + ((V(4) * pChi) * pChi);
            TLanes polar = TLanes.Greater(normPolar2, TLanes.Create(0)) & IsFinite(gPolar) & IsFinite(normPolar2);
            TLanes kPolar = gPolar / normPolar2;
            TLanes chiNew = chi + (kPolar * dTheta);
            TLanes pChiNew = pChi - ((V(2) * kPolar) * pChi);
            chi = TLanes.Select(polar, chiNew, chi);
            pChi = TLanes.Select(polar, pChiNew, pChi);
            projection = TLanes.Max(TLanes.Abs(g), TLanes.Abs(gPolar));
        }

        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        private static TLanes IsFinite(TLanes x) => TLanes.Less(TLanes.Abs(x), V(double.PositiveInfinity));
    }
}
