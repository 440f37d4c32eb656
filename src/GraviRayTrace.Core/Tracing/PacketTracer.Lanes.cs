using System;
using System.Numerics;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

// The hand-off between a packet's lanes and the scalar tracer's code: starts, event location, events and ends.
internal partial struct PacketTracer<TLanes>
    where TLanes : struct, ILanes<TLanes>
{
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
            (EventCoordinate coordinate, double target, EventKind kind) = RayTracer.Candidate(BitOperations.TrailingZeroCount(lane.Candidates), lane.Flags);
            lane.Candidates &= lane.Candidates - 1;
            if (kind == lane.Aimed && AimedEvent(l, coordinate, target, bounds, tolerance, out double tAimed))
            {
                RayTracer.Consider(tAimed, true, kind, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
                continue;
            }

            // Locate's start, from the trial step's two ends.
            int x = coordinate.Coordinate, p = coordinate.Momentum;
            if (lane.Search.Begin(_y[x][l] - target, lane.Trial[x] - target, _y[p][l], lane.Trial[p], lane.HTaken, tolerance, out double t))
            {
                RayTracer.Consider(t, false, kind, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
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
        KerrState y0 = Get(_y, l), f0 = Get(_dydt, l), f = default;

        new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(lane.Trial, ref f);
        lane.Evaluations++;
        if (!RayTracer.AimedEventAt(y0, f0, lane.Trial, f, coordinate, target, lane.HTaken, tolerance, out t, out KerrState located))
        {
            return false;
        }

        Set(ref _yNew, l, located);
        return true;
    }

    /// <summary>Locate's iteration after the lane's step to its t; then, once located, the next candidate.</summary>
    private void LocateStep(int l, in TraceBounds bounds, double tolerance)
    {
        ref LaneRay lane = ref _lanes[l];
        double tStep = lane.Search.T;
        if (lane.Search.Next(_yNew[lane.X][l] - lane.Target, _yNew[lane.P][l], out double t))
        {
            RayTracer.Consider(t, true, lane.Locating, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
            NextCandidate(l, bounds, tolerance);
            return;
        }

        if (lane.Search.Newton)
        {
            // Locate's Euler finish, on the lane's numbers as the scalar loop has them.
            KerrState y0 = Get(_y, l), f0 = Get(_dydt, l), y = Get(_yNew, l), f = default;

            new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(y, ref f);
            lane.Evaluations++;
            if (RayTracer.EulerFinish(y0, f0, y, f, lane.P, tStep, t - tStep, tolerance, out KerrState located))
            {
                Set(ref _yNew, l, located);

                RayTracer.Consider(t, true, lane.Locating, ref lane.Kind, ref lane.TEvent, ref lane.InProposal);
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
            RayStart start = RayTracer.ThroughThePole(starts[index], out double poleTurn);
            var ray = new RayProgress(start, bounds, poleTurn, _startTolerance[k]);
            if (ray.Equatorial && bounds.HasDisc && bounds.InDisc(1 / start.State[KerrPhotonSystem.U]))
            {
                var integrator = RayTracer.Begin(start, bounds, ray.Tolerance);
                results[index] = ray.Finish(ref integrator, RayOutcome.Disc, RayTracer.HalfPi, 0, start.Distance);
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

            SetConstants(ref _constants, l, start.Constants);
            _tolerance[l] = ray.Tolerance;
            _uHorizon[l] = ray.UHorizon;
            _notEquatorial[l] = ray.Equatorial ? 0 : AllBits;
            _throughPoles[l] = ray.ThroughPoles ? AllBits : 0;
            _discEdges[l] = ray.Equatorial && bounds.HasDisc ? AllBits : 0;
            _predictive[l] = RayTracer.StaysOutside(start) ? AllBits : 0;
            _hAccepted[l] = 0;
            _rootAccepted[l] = 0;
            return true;
        }

        _lanes[l].Ray = -1;
        return false;
    }

    /// <summary>A ray's coefficients into lane <paramref name="l"/>, as <see cref="PhotonCoefficients"/> derives them.</summary>
    private static void SetConstants(ref LaneConstants constants, int l, in PhotonConstants c)
    {
        var k = new PhotonCoefficients(c);
        constants.A[l] = k.A.Value;
        constants.A2[l] = k.A2.Value;
        constants.Lambda[l] = k.Lambda.Value;
        constants.ALambda[l] = k.ALambda.Value;
        constants.Lambda2[l] = k.Lambda2.Value;
        constants.Eta[l] = k.Eta.Value;
        constants.U2[l] = k.U2.Value;
        constants.U3[l] = k.U3.Value;
        constants.U4[l] = k.U4.Value;
        constants.C1[l] = k.C1.Value;
        constants.C2[l] = k.C2.Value;
        constants.C3[l] = k.C3.Value;
        constants.PolarMomentumBound[l] = c.PolarMomentumBound;
    }

    /// <summary>Lane <paramref name="l"/>'s state, out of the packet's components.</summary>
    private static KerrState Get(in LaneState lanes, int l)
    {
        KerrState state = default;
        for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
        {
            state[i] = lanes[i][l];
        }

        return state;
    }

    /// <summary>Writes a state into lane <paramref name="l"/> of the packet's components.</summary>
    private static void Set(ref LaneState lanes, int l, in KerrState state)
    {
        for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
        {
            lanes[i][l] = state[i];
        }
    }

    private void Put(int l, in KerrState y, in KerrState dydt)
    {
        Set(ref _y, l, y);
        Set(ref _dydt, l, dydt);
    }

    /// <summary>A scalar integrator where lane <paramref name="l"/> stands.</summary>
    private readonly CashKarpIntegrator<KerrPhotonSystem, KerrState> Resume(int l, in TraceBounds bounds)
    {
        ref readonly LaneRay lane = ref _lanes[l];
        var system = new KerrPhotonSystem(lane.Constants, bounds.Metric);
        var control = new StepControl(lane.Progress.Tolerance, lane.Progress.Tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
        var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(system, control);
        KerrState y = Get(_y, l), dydt = Get(_dydt, l), proposed = Get(_yNew, l);

        integrator.Restore(y, dydt, proposed, lane.Evaluations, lane.Accepted, lane.Rejected, lane.MaxProjection, (_hAccepted[l], _rootAccepted[l]));
        integrator.Predictive = _predictive[l] != 0;
        return integrator;
    }

    /// <summary>The scalar loop's last part of an event step, for a lane whose step to its event is committed: the event itself.</summary>
    private void HandleEvent(int l, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, ref int active)
    {
        ref LaneRay lane = ref _lanes[l];
        KerrState y = Get(_y, l);

        // OnEvent's commonest cases on the lane's own state and counts, with no integrator resumed: an event that
        // ends the ray, and an equator crossing off the disc (then f there, as Refresh evaluates it).
        if (RayTracer.Ending(lane.Kind, lane.Progress, bounds, y) is (RayOutcome, double, double, double) end)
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
            RayTracer.CrossEquator(ref lane.Progress, ref y);
            new KerrPhotonSystem(lane.Constants, bounds.Metric).Evaluate(y, ref dydt);
            lane.Evaluations++;
            Put(l, y, dydt);
            return;
        }

        var integrator = Resume(l, bounds);
        NoRayObserver none = default;
        RayResult? result = RayTracer.OnEvent(ref integrator, ref lane.Progress, ref none, bounds, lane.Kind);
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
}
