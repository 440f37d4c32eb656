using System;
using System.Numerics;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Rays in packets of sixteen, each lane with its own step size, its own accept or reject and its own events, and a
/// finished lane refilled with the next ray (<see cref="RayTracer.TraceMany"/> chooses the registers).
/// </summary>
/// <remarks>
/// <para>
/// Every ray's result is bit for bit what <see cref="RayTracer.Trace(in RayStart, in TraceBounds, in TraceSettings)"/>
/// gives it, whatever its lane mates and whatever the width, by construction: the arithmetic that dominates the time
/// (the right-hand side with its sine and cosine, the six Cash-Karp stages, the error norm, the step's growth or
/// shrink, the event masks, the projection and the commit) is the scalar tracer's own, written once for every width
/// (<see cref="KerrEquations"/>, <see cref="CashKarpStages"/>, <see cref="StepControl"/>, <see cref="EventMasks{T}"/>)
/// and run here on whole packets, and so are a trial's common outcomes (accepted with no event, or rejected and
/// retried: four lane-steps in five). What is rare or branchy (a ray's start, the trials that meet an event, event
/// location and the event itself) is the scalar tracer's code, called on one lane's numbers.
/// </para>
/// <para>
/// Stages, a file each: this one the loop and the classification of a step's outcomes; PacketTracer.Lanes.cs the
/// hand-off of a lane to the scalar code and back (starts, events, ends); PacketTracer.Steps.cs the packet's
/// arithmetic (first steps, Cash-Karp stages, commit). The code is compiled for each width (a struct type argument),
/// as TensorPrimitives does with its operators.
/// </para>
/// <para>
/// Invariants: a lane's vector lanes always hold one ray's state at the same point; the numbers of the common paths
/// (the step sizes, the mode, the counts, Mino) are held per lane in the packet, and the lane's own fields hold them
/// only between <c>ToLane</c> and <c>FromLane</c>, around the scalar code that runs on that lane.
/// </para>
/// </remarks>
/// <typeparam name="TLanes">The registers the arithmetic runs in.</typeparam>
internal partial struct PacketTracer<TLanes>
    where TLanes : struct, ILanes<TLanes>
{
    private const int Lanes = LaneBits.Count;

    /// <summary>Gets a mask lane's true, as a double (all bits set).</summary>
    private static double AllBits => BitConverter.Int64BitsToDouble(-1);
    private LaneState _y;
    private LaneState _dydt;
    private LaneState _yNew;
    private LaneStages _k;
    private LaneDoubles _hTry;
    private LaneDoubles _error;
    private LaneDoubles _tolerance;

    // The trial's growth factor (StepControl.AcceptedGrowth) and its retry (StepControl.Retry), per lane.
    private LaneDoubles _growth;
    private LaneDoubles _retry;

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
        double uOuter = bounds.UOuter, uInner = bounds.UInner;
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
                double aim = RayTracer.Aim(_y[KerrPhotonSystem.U][l], _y[KerrPhotonSystem.PU][l], _dydt[KerrPhotonSystem.PU][l], _y[KerrPhotonSystem.Chi][l], _y[KerrPhotonSystem.PChi][l], _dydt[KerrPhotonSystem.PChi][l], lane.Constants, lane.Progress.Equatorial, _hTry[l], out lane.AimedAt);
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
            // TryAdvance's acceptance (its growth Classify's, StepControl.AcceptedGrowth), then Advance's turning-point
            // check, then the event flags.
            double hTry = lane.HTry;
            if (_predictive[l] != 0)
            {
                _hAccepted[l] = hTry;
                _rootAccepted[l] = _root[l];
            }

            lane.H = hTry * _growth[l];
            lane.HTaken = hTry;
            lane.Mode = LaneMode.Idle;
            if (RayTracer.SkippedTurn(_yNew[KerrPhotonSystem.Chi][l], lane.Progress))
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
            lane.Trial = Get(_yNew, l);

            lane.Candidates = flags.Candidates;
            lane.Aimed = hTry == _aim[l] ? lane.AimedAt : EventKind.None;
            lane.Kind = EventKind.None;
            lane.TEvent = double.PositiveInfinity;
            lane.InProposal = false;
            NextCandidate(l, bounds, lane.Progress.Tolerance);
            return;
        }

        lane.Rejected++;
        lane.HTry = _retry[l];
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
        TLanes idle = Load(ref _active) & TLanes.Equal(Load(ref _mode), V((int)LaneMode.Idle));
        return TLanes.Bits(idle & TLanes.LessOrEqual(V(maxSteps), Load(ref _accepted)));
    }

    /// <summary>
    /// TryAdvance's first try for every idle lane: the next step within the ray's cap and the largest, not aimed yet.
    /// </summary>
    /// <returns>
    /// The idle lanes that pass <see cref="RayTracer.EscapeAim"/>'s or <see cref="RayTracer.CrossingAim"/>'s first test (moving toward
    /// infinity or the equator, its linear estimate of the time to it below AimWindow trials).
    /// </returns>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private uint BeginTrials()
    {
        TLanes mode = Load(ref _mode);
        TLanes idle = Load(ref _active) & TLanes.Equal(mode, V((int)LaneMode.Idle));
        TLanes h = TLanes.Min(Load(ref _h), Load(ref _limit));
        Store(TLanes.Select(idle, h, Load(ref _hTry)), ref _hTry);
        Store(TLanes.Select(idle, V((int)LaneMode.Trying), mode), ref _mode);
        Store(TLanes.Select(idle, V(double.PositiveInfinity), Load(ref _aim)), ref _aim);
        TLanes u = Load(ref _y[KerrPhotonSystem.U]), pu = Load(ref _y[KerrPhotonSystem.PU]);
        TLanes psi = Load(ref _y[KerrPhotonSystem.Chi]) - V(RayTracer.HalfPi), pChi = Load(ref _y[KerrPhotonSystem.PChi]);
        TLanes escaping = TLanes.Greater(u, V(0)) & TLanes.Less(pu, V(0)) & TLanes.Less(u + ((V(RayTracer.AimWindow) * h) * pu), V(0));
        TLanes crossing = Load(ref _notEquatorial) & TLanes.Greater(pChi, V(0)) & TLanes.Less(psi, V(0)) & TLanes.Greater(psi + ((V(RayTracer.AimWindow) * h) * pChi), V(0));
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
        TLanes live = Load(ref _active);
        Store(Load(ref _evaluations) + TLanes.Select(live, V(5), V(0)), ref _evaluations);
        TLanes err = Load(ref _error), h = Load(ref _hTry);
        TLanes trying = live & TLanes.Equal(Load(ref _mode), V((int)LaneMode.Trying));
        TLanes acceptable = TLanes.LessOrEqual(err, V(1));

        // TryAdvance's growth for the lanes it may accept (the predictive cap's root taken only there), and its retry.
        TLanes hPrevious = Load(ref _hAccepted), rootPrevious = Load(ref _rootAccepted);
        TLanes growth = StepControl.AcceptedGrowth(err, h, hPrevious, rootPrevious, Load(ref _predictive) & trying & acceptable, out TLanes root);
        TLanes retry = StepControl.Retry(h, err);
        Store(growth, ref _growth);
        Store(root, ref _root);
        Store(retry, ref _retry);

        // Advance's turning-point check and FirstEvent's flags, as the scalar code takes them (EventMasks).
        TLanes u0 = Load(ref _y[KerrPhotonSystem.U]), u1 = Load(ref _yNew[KerrPhotonSystem.U]), chi1 = Load(ref _yNew[KerrPhotonSystem.Chi]);
        TLanes throughPoles = Load(ref _throughPoles);
        var events = new EventMasks<TLanes>(u0, u1, chi1, Load(ref _uHorizon), Load(ref _notEquatorial), throughPoles, Load(ref _discEdges), V(uOuter), V(uInner));
        TLanes accept = trying & acceptable & ~EventMasks<TLanes>.SkippedTurn(chi1, throughPoles) & ~events.Any;
        TLanes reject = trying & ~acceptable & TLanes.LessOrEqual(V(TraceSettings.MinStep), retry);

        Store(TLanes.Select(accept, h * growth, Load(ref _h)), ref _h);
        Store(TLanes.Select(accept, h, Load(ref _hTaken)), ref _hTaken);
        Store(TLanes.Select(accept, h, hPrevious), ref _hAccepted);
        Store(TLanes.Select(accept, root, rootPrevious), ref _rootAccepted);
        Store(TLanes.Select(accept, V((int)LaneMode.Idle), Load(ref _mode)), ref _mode);
        Store(accept, ref _commit);
        Store(Load(ref _rejected) + TLanes.Select(reject, V(1), V(0)), ref _rejected);
        Store(TLanes.Select(reject, retry, h), ref _hTry);
        return TLanes.Bits(live & ~(accept | reject));
    }
}
