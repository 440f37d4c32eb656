using System;
using System.Numerics;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>The event stage: which event a trial step holds first, and where (FirstEvent, Locate, the Euler finish).</summary>
public static partial class RayTracer
{
    /// <summary>
    /// Which event, if any, the trial step holds first, and when; and whether <c>Proposed</c> holds the state there
    /// already (the last step of its search), so the tracer need not step to it again. The event a trial was aimed at
    /// (<see cref="Aim"/>) is first taken as one Euler step back from the trial's end (<see cref="AimedEvent"/>).
    /// </summary>
    private static EventKind FirstEvent(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, in RayProgress ray, in TraceBounds bounds, double hTaken, double tolerance, EventKind aimed, out double tEvent, out bool inProposal)
    {
        double u1 = integrator.Proposed[KerrPhotonSystem.U];
        double chi1 = integrator.Proposed[KerrPhotonSystem.Chi];
        double u0 = integrator.State[KerrPhotonSystem.U];

        // Flags first (cheap), then locate only what was flagged; locating overwrites Proposed, so every search starts
        // from the trial step's own end.
        var flags = new EventFlags(u0, u1, chi1, ray, bounds);
        EventKind kind = EventKind.None;
        tEvent = double.PositiveInfinity;
        inProposal = false;
        if (!flags.Any)
        {
            return kind;
        }

        KerrState trial = integrator.Proposed;
        for (uint candidates = flags.Candidates; candidates != 0; candidates &= candidates - 1)
        {
            (EventCoordinate coordinate, double target, EventKind candidateKind) = Candidate(BitOperations.TrailingZeroCount(candidates), flags);
            double t;
            bool stepped;
            if (candidateKind == aimed && AimedEvent(ref integrator, trial, coordinate, target, hTaken, tolerance, out double tAimed))
            {
                t = tAimed;
                stepped = true;
            }
            else
            {
                t = Locate(ref integrator, trial, coordinate, target, hTaken, tolerance, out stepped);
            }

            Consider(t, stepped, candidateKind, ref kind, ref tEvent, ref inProposal);
        }

        return kind;
    }

    /// <summary>
    /// FirstEvent's update after one search: the earliest located time so far, its event, and whether the proposal
    /// holds its state (a search that stepped overwrote the proposal with its own last step).
    /// </summary>
    internal static void Consider(double t, bool stepped, EventKind candidate, ref EventKind kind, ref double tEvent, ref bool inProposal)
    {
        if (t < tEvent)
        {
            tEvent = t;
            kind = candidate;
            inProposal = stepped;
        }
        else if (stepped)
        {
            inProposal = false;
        }
    }

    /// <summary>
    /// FirstEvent's candidates in the order it considers them (the first located wins a tie; <see cref="EventFlags.Candidates"/>
    /// has a bit for each, in this order): the coordinate and target its search solves for, and the event.
    /// </summary>
    internal static (EventCoordinate Coordinate, double Target, EventKind Kind) Candidate(int index, in EventFlags flags) => index switch
    {
        0 => (KerrPhotonSystem.Radial, 0.0, EventKind.Escape),
        1 => (KerrPhotonSystem.Radial, flags.UHorizon, EventKind.Horizon),
        2 => (KerrPhotonSystem.Polar, HalfPi, EventKind.Equator),
        3 => (KerrPhotonSystem.Polar, 0.0, EventKind.Pole),
        4 => (KerrPhotonSystem.Radial, flags.UOuter, EventKind.DiscEdge),
        _ => (KerrPhotonSystem.Radial, flags.UInner, EventKind.DiscEdge),
    };

    /// <summary>
    /// The step length t in [0, hTaken] at which <paramref name="coordinate"/> equals <paramref name="target"/>
    /// (see <see cref="EventSearch"/>). <paramref name="stepped"/> says whether <c>Proposed</c> holds the state at t
    /// (the search's last step); else t is 0, the committed state.
    /// </summary>
    private static double Locate(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, in KerrState trial, EventCoordinate coordinate, double target, double hTaken, double tolerance, out bool stepped)
    {
        int x = coordinate.Coordinate, p = coordinate.Momentum;
        var search = default(EventSearch);
        stepped = false;
        if (search.Begin(integrator.State[x] - target, trial[x] - target, integrator.State[p], trial[p], hTaken, tolerance, out double t))
        {
            return t;
        }

        stepped = true;
        while (true)
        {
            integrator.StepExact(t);
            double tStep = t;
            if (search.Next(integrator.Proposed[x] - target, integrator.Proposed[p], out t))
            {
                return t;
            }

            if (search.Newton)
            {
                KerrState derivative = default;
                integrator.EvaluateProposed(ref derivative);
                if (EulerFinish(integrator.State, integrator.Derivative, integrator.Proposed, derivative, p, tStep, t - tStep, tolerance, out KerrState located))
                {
                    integrator.Propose(located);
                    return t;
                }
            }
        }
    }

    /// <summary>
    /// The event of a trial aimed past it (<see cref="Aim"/>): Newton's correction from the trial's end, δ = -(g - target)
    /// / g' there, taken as one Euler step where <see cref="EulerFinish"/> finds it as close as the search asks; else
    /// false, and the search runs as for any event. Costs one evaluation.
    /// </summary>
    /// <param name="integrator">The integrator (its proposal may hold an earlier candidate's search step by now).</param>
    /// <param name="trial">The trial's end.</param>
    /// <param name="coordinate">The event's coordinate and momentum.</param>
    /// <param name="target">The coordinate's value at the event.</param>
    /// <param name="hTaken">The trial step.</param>
    /// <param name="tolerance">The ray's tolerance.</param>
    /// <param name="t">The event's step length, when it returns true.</param>
    /// <returns>Whether the proposal now holds the event's state.</returns>
    internal static bool AimedEvent(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, in KerrState trial, EventCoordinate coordinate, double target, double hTaken, double tolerance, out double t)
    {
        // f at the trial's end itself: a candidate before this one (the horizon's, say) may have searched, and left
        // its own last step in the proposal.
        KerrState derivative = default;
        integrator.EvaluateAt(trial, ref derivative);
        if (AimedEventAt(integrator.State, integrator.Derivative, trial, derivative, coordinate, target, hTaken, tolerance, out t, out KerrState located))
        {
            integrator.Propose(located);
            return true;
        }

        return false;
    }

    /// <summary>
    /// <see cref="AimedEvent"/>'s arithmetic on the numbers themselves (the scalar tracer's integrator or a packet lane):
    /// Newton's correction δ = -(g - target) / g' at the trial's end, taken as one Euler step where
    /// <see cref="EulerFinish"/> finds it close enough.
    /// </summary>
    /// <param name="y0">The committed state.</param>
    /// <param name="f0">f there.</param>
    /// <param name="trial">The trial's end.</param>
    /// <param name="fTrial">f there.</param>
    /// <param name="coordinate">The event's coordinate and momentum.</param>
    /// <param name="target">The coordinate's value at the event.</param>
    /// <param name="hTaken">The trial step.</param>
    /// <param name="tolerance">The ray's tolerance.</param>
    /// <param name="t">The event's step length.</param>
    /// <param name="located">The event's state, when it returns true.</param>
    /// <returns>Whether the Euler step is close enough.</returns>
    internal static bool AimedEventAt(in KerrState y0, in KerrState f0, in KerrState trial, in KerrState fTrial, EventCoordinate coordinate, double target, double hTaken, double tolerance, out double t, out KerrState located)
    {
        int x = coordinate.Coordinate, p = coordinate.Momentum;
        double delta = -(trial[x] - target) / trial[p];
        t = hTaken + delta;
        return EulerFinish(y0, f0, trial, fTrial, p, hTaken, delta, tolerance, out located);
    }

    /// <summary>
    /// The event's state one Euler step of Newton's correction <paramref name="delta"/> past a search's step, where
    /// that lands as close to the event as the search asks (else false, and the search takes its next Cash-Karp step):
    /// one evaluation instead of a step's five. Nearly every event needed a second step before (its first correction
    /// 1e-8 to 1e-5 of the trial step, past the search's resolution, far inside Euler's reach).
    /// </summary>
    /// <remarks>
    /// <para>Its error in component i: δ²/2 |y_i''| from the Euler step, with y'' taken as f's mean change over the
    /// step, (f(t) - f(0)) / t; and |f_i| times Newton's own error in the time, δ²/2 |g''/g'|, where g' is the
    /// coordinate's momentum and g'' that momentum's derivative, both known at t. Each must be at most
    /// <see cref="EventSearch.ResolutionPerTolerance"/> of what the step control lets one step err by in that
    /// component, tolerance x (1 + |y_i|).</para>
    /// <para>The scalar tracer and a packet lane call it with the same numbers, so both give the same bits.</para>
    /// </remarks>
    /// <param name="y0">The committed state (the step's start).</param>
    /// <param name="f0">f there.</param>
    /// <param name="y">The state after the search's step.</param>
    /// <param name="f">f there.</param>
    /// <param name="momentum">The event coordinate's momentum component.</param>
    /// <param name="t">The search's step.</param>
    /// <param name="delta">Newton's correction to it.</param>
    /// <param name="tolerance">The ray's tolerance.</param>
    /// <param name="located">The event's state, when it returns true.</param>
    /// <returns>Whether the Euler step is close enough.</returns>
    internal static bool EulerFinish(in KerrState y0, in KerrState f0, in KerrState y, in KerrState f, int momentum, double t, double delta, double tolerance, out KerrState located)
    {
        located = y;
        double delta2 = 0.5 * delta * delta;
        double timeError = delta2 * Math.Abs(f[momentum] / y[momentum]);
        if (!(t > 0) || !double.IsFinite(timeError))
        {
            return false;
        }

        for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
        {
            double error = (delta2 * Math.Abs(f[i] - f0[i]) / t) + (timeError * Math.Abs(f[i]));
            if (!(error <= EventSearch.ResolutionPerTolerance * tolerance * (1 + Math.Abs(y[i]))))
            {
                return false;
            }

            located[i] = y[i] + (delta * f[i]);
        }

        return true;
    }
}
