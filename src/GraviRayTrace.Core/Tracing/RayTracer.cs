using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Traces one photon backward from the observer to its end: the horizon, the disc, or infinity.
/// </summary>
/// <remarks>
/// <para>Stages: <see cref="RayGeometry"/> sets up the start; the integration loop takes adaptive
/// Cash-Karp steps of <see cref="KerrPhotonSystem"/>; each trial step is checked for events, and an event
/// is located to full precision by Newton iteration on the step length from the state before it (each
/// iterate is a full Cash-Karp step, the event function's derivative is the state's own momentum
/// component), never by stepping past it.</para>
/// <para>Events: escape (u = 0), horizon (r = r+ (1 + margin)), equator crossing (χ = π/2: disc hit or
/// mirror χ → π - χ and count), pole passage for lambda = 0 rays (χ = 0: reflect χ → -χ, φ += π).
/// A step is capped at an eighth of the exact Mino-time polar period
/// (<see cref="PhotonConstants.MinoPolarPeriod"/>): crossings are half a period apart, so no step can
/// hold two of them, however close to the equator the polar turning point lies.</para>
/// <para>Nothing here allocates: state and workspace live on the stack.</para>
/// </remarks>
public static class RayTracer
{
    private const double HalfPi = Math.PI / 2;

    /// <summary>The radius at which a ray counts as fallen in.</summary>
    /// <param name="spin">a.</param>
    /// <param name="settings">The settings.</param>
    /// <returns>r+ (1 + margin).</returns>
    public static double StopRadius(double spin, in TraceSettings settings) =>
        Kerr.OuterHorizon(spin) * (1 + settings.HorizonMargin);

    /// <summary>Traces a validated ray.</summary>
    /// <param name="request">The ray (see <see cref="RayRequest.Validate"/>).</param>
    /// <param name="settings">Integrator settings; the request's own tolerance wins.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace(in RayRequest request, in TraceSettings settings)
    {
        NoRayObserver none = default;
        return Trace(request, settings, ref none);
    }

    /// <summary>Traces a validated ray, reporting its points.</summary>
    /// <typeparam name="TObserver">Receives points; a struct so the no-op one vanishes.</typeparam>
    /// <param name="request">The ray (see <see cref="RayRequest.Validate"/>).</param>
    /// <param name="settings">Integrator settings; the request's own tolerance wins.</param>
    /// <param name="observer">The observer.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace<TObserver>(in RayRequest request, in TraceSettings settings, ref TObserver observer)
        where TObserver : struct, IRayObserver
    {
        TraceSettings s = settings.WithTolerance(request.Tolerance);
        RayGeometry geometry = RayGeometry.Create(request);
        PhotonConstants constants = geometry.Constants;
        var system = new KerrPhotonSystem(constants);
        var control = new StepControl(s.Tolerance, s.Tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);

        Span<double> workspace = stackalloc double[CashKarpIntegrator<KerrPhotonSystem>.WorkspacePerComponent * KerrPhotonSystem.StateSize];
        Span<double> y0 = stackalloc double[KerrPhotonSystem.StateSize];
        double u0 = 1 / request.Distance;
        y0[KerrPhotonSystem.U] = u0;
        y0[KerrPhotonSystem.PU] = Math.Sqrt(Math.Max(0, constants.RadialPotential(u0)));
        y0[KerrPhotonSystem.Chi] = geometry.Chi0;
        y0[KerrPhotonSystem.PChi] = geometry.PChi0;
        y0[KerrPhotonSystem.Phi] = geometry.Phi0;

        var integrator = new CashKarpIntegrator<KerrPhotonSystem>(system, control, workspace);
        integrator.Reset(y0);

        var state = new TraceState
        {
            South = geometry.StartsSouth,
            UStop = 1 / StopRadius(request.Spin, s),
            HasDisc = request.HasDisc,
            DiscInner = request.EffectiveDiscInner,
            DiscOuter = request.EffectiveDiscOuter,
            ThroughPoles = constants.Lambda == 0,
            Equatorial = geometry.Equatorial,
        };

        double stepCap = constants.MinoPolarPeriod() / 8;
        double h = integrator.InitialStep();
        double mino = 0;
        int extraRejections = 0;
        Report(ref observer, integrator.State, state.South, mino);

        if (state.Equatorial && state.HasDisc && state.InDisc(1 / u0))
        {
            // An in-plane observer inside the disc sees the disc at its own position.
            return Finish(ref integrator, RayOutcome.Disc, HalfPi, 0, request.Distance, 0, extraRejections, mino, UndeterminedReason.None);
        }

        while (true)
        {
            if (integrator.AcceptedSteps >= s.MaxSteps)
            {
                return Finish(ref integrator, RayOutcome.Undetermined, double.NaN, double.NaN, double.NaN, state.Crossings, extraRejections, mino, UndeterminedReason.StepBudget);
            }

            if (!integrator.TryAdvance(ref h, stepCap, out double hTaken))
            {
                return Finish(ref integrator, RayOutcome.Undetermined, double.NaN, double.NaN, double.NaN, state.Crossings, extraRejections, mino, UndeterminedReason.StepUnderflow);
            }

            ReadOnlySpan<double> trial = integrator.Proposed;
            if (trial[KerrPhotonSystem.Chi] < 0 && !state.ThroughPoles)
            {
                // A ray with lambda != 0 turns before the pole; a step past it skipped the turning point.
                extraRejections++;
                h = hTaken * 0.25;
                if (h < TraceSettings.MinStep)
                {
                    return Finish(ref integrator, RayOutcome.Undetermined, double.NaN, double.NaN, double.NaN, state.Crossings, extraRejections, mino, UndeterminedReason.StepUnderflow);
                }

                continue;
            }

            EventKind kind = FirstEvent(ref integrator, state, hTaken, out double tEvent);
            if (kind == EventKind.None)
            {
                integrator.Commit();
                mino += hTaken;
                Report(ref observer, integrator.State, state.South, mino);
                continue;
            }

            integrator.StepExact(tEvent);
            integrator.Commit();
            mino += tEvent;
            ReadOnlySpan<double> y = integrator.State;
            switch (kind)
            {
                case EventKind.Escape:
                    integrator.SetComponent(KerrPhotonSystem.U, 0);
                    Report(ref observer, integrator.State, state.South, mino);
                    return Finish(ref integrator, RayOutcome.Escaped, state.Theta(y[KerrPhotonSystem.Chi]), y[KerrPhotonSystem.Phi], double.NaN, state.Crossings, extraRejections, mino, UndeterminedReason.None);

                case EventKind.Horizon:
                    Report(ref observer, integrator.State, state.South, mino);
                    return Finish(ref integrator, RayOutcome.Horizon, double.NaN, double.NaN, double.NaN, state.Crossings, extraRejections, mino, UndeterminedReason.None);

                case EventKind.DiscEdge:
                    Report(ref observer, integrator.State, state.South, mino);
                    return Finish(ref integrator, RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], 1 / y[KerrPhotonSystem.U], state.Crossings, extraRejections, mino, UndeterminedReason.None);

                case EventKind.Equator:
                {
                    Report(ref observer, integrator.State, state.South, mino);
                    double r = 1 / y[KerrPhotonSystem.U];
                    if (state.HasDisc && state.InDisc(r))
                    {
                        return Finish(ref integrator, RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], r, state.Crossings, extraRejections, mino, UndeterminedReason.None);
                    }

                    // Into the other hemisphere: the same equations with χ measured from the other pole.
                    state.Crossings++;
                    state.South = !state.South;
                    integrator.SetComponent(KerrPhotonSystem.Chi, Math.PI - y[KerrPhotonSystem.Chi]);
                    integrator.SetComponent(KerrPhotonSystem.PChi, -y[KerrPhotonSystem.PChi]);
                    integrator.Refresh();
                    break;
                }

                case EventKind.Pole:
                    // lambda = 0: the equations are odd in χ, so reflecting is exact; the azimuth jumps by pi.
                    integrator.SetComponent(KerrPhotonSystem.Chi, Math.Abs(y[KerrPhotonSystem.Chi]));
                    integrator.SetComponent(KerrPhotonSystem.PChi, -y[KerrPhotonSystem.PChi]);
                    integrator.SetComponent(KerrPhotonSystem.Phi, y[KerrPhotonSystem.Phi] + Math.PI);
                    integrator.Refresh();
                    Report(ref observer, integrator.State, state.South, mino);
                    break;
            }
        }
    }

    private static void Report<TObserver>(ref TObserver observer, ReadOnlySpan<double> y, bool south, double mino)
        where TObserver : struct, IRayObserver
    {
        double u = y[KerrPhotonSystem.U];
        double chi = y[KerrPhotonSystem.Chi];
        observer.OnPoint(mino, u > 0 ? 1 / u : double.PositiveInfinity, south ? Math.PI - chi : chi, y[KerrPhotonSystem.Phi]);
    }

    /// <summary>Which event, if any, the trial step holds first, and when.</summary>
    private static EventKind FirstEvent(ref CashKarpIntegrator<KerrPhotonSystem> integrator, in TraceState state, double hTaken, out double tEvent)
    {
        ReadOnlySpan<double> trial = integrator.Proposed;
        double u1 = trial[KerrPhotonSystem.U];
        double chi1 = trial[KerrPhotonSystem.Chi];
        double u0 = integrator.State[KerrPhotonSystem.U];

        // Flags first (cheap), then locate only what was flagged; locating overwrites Proposed.
        bool escape = u1 <= 0;
        bool horizon = u1 >= state.UStop;
        bool equator = !state.Equatorial && chi1 >= HalfPi;
        bool pole = state.ThroughPoles && chi1 < 0;
        double uOuter = 1 / state.DiscOuter, uInner = 1 / state.DiscInner;
        bool outerEdge = state.Equatorial && state.HasDisc && u0 < uOuter && u1 >= uOuter;
        bool innerEdge = state.Equatorial && state.HasDisc && u0 > uInner && u1 <= uInner;

        EventKind kind = EventKind.None;
        tEvent = double.PositiveInfinity;
        if (!(escape || horizon || equator || pole || outerEdge || innerEdge))
        {
            return kind;
        }

        Consider(ref integrator, escape, KerrPhotonSystem.U, 0, hTaken, EventKind.Escape, ref kind, ref tEvent);
        Consider(ref integrator, horizon, KerrPhotonSystem.U, state.UStop, hTaken, EventKind.Horizon, ref kind, ref tEvent);
        Consider(ref integrator, equator, KerrPhotonSystem.Chi, HalfPi, hTaken, EventKind.Equator, ref kind, ref tEvent);
        Consider(ref integrator, pole, KerrPhotonSystem.Chi, 0, hTaken, EventKind.Pole, ref kind, ref tEvent);
        Consider(ref integrator, outerEdge, KerrPhotonSystem.U, uOuter, hTaken, EventKind.DiscEdge, ref kind, ref tEvent);
        Consider(ref integrator, innerEdge, KerrPhotonSystem.U, uInner, hTaken, EventKind.DiscEdge, ref kind, ref tEvent);
        return kind;
    }

    private static void Consider(ref CashKarpIntegrator<KerrPhotonSystem> integrator, bool flagged, int index, double target, double hTaken, EventKind candidate, ref EventKind kind, ref double tEvent)
    {
        if (!flagged)
        {
            return;
        }

        double t = Locate(ref integrator, index, target, hTaken);
        if (t < tEvent)
        {
            tEvent = t;
            kind = candidate;
        }
    }

    /// <summary>
    /// The step length t in [0, hTaken] at which component <paramref name="index"/> equals
    /// <paramref name="target"/>: safeguarded Newton iteration, whose derivative is the next state
    /// component (p_u for u, p_χ for χ), bracketed by the sign change across the trial step.
    /// </summary>
    private static double Locate(ref CashKarpIntegrator<KerrPhotonSystem> integrator, int index, double target, double hTaken)
    {
        double lo = 0, hi = hTaken;
        double gLo = integrator.State[index] - target;
        double gHi = integrator.Proposed[index] - target;
        if (gLo == 0)
        {
            return 0;
        }

        // Start from the secant, which is already close for a smooth step.
        double t = gLo == gHi ? hi : lo + ((hi - lo) * gLo / (gLo - gHi));
        for (int iteration = 0; iteration < 40; iteration++)
        {
            integrator.StepExact(t);
            double g = integrator.Proposed[index] - target;
            double slope = integrator.Proposed[index + 1];
            if (g == 0)
            {
                return t;
            }

            if ((g > 0) == (gLo > 0))
            {
                lo = t;
                gLo = g;
            }
            else
            {
                hi = t;
            }

            double next = t - (g / slope);
            if (!(next > lo && next < hi))
            {
                next = 0.5 * (lo + hi);
            }

            // Converged: Newton's last correction is below the resolution of t. The event handlers do
            // not need a particular side of the root (they set or reflect the located component).
            if (Math.Abs(next - t) <= 4 * double.Epsilon + (2e-16 * Math.Abs(t)) || hi - lo <= 2e-16 * hi)
            {
                return next;
            }

            t = next;
        }

        return t;
    }

    private static RayResult Finish(ref CashKarpIntegrator<KerrPhotonSystem> integrator, RayOutcome outcome, double theta, double phi, double r, int crossings, int extraRejections, double mino, UndeterminedReason reason)
    {
        return new RayResult(
            outcome,
            theta,
            phi,
            r,
            crossings,
            integrator.AcceptedSteps,
            integrator.RejectedSteps + extraRejections,
            integrator.Evaluations,
            integrator.MaxProjection,
            mino,
            reason);
    }

    private enum EventKind
    {
        None,
        Escape,
        Horizon,
        Equator,
        Pole,
        DiscEdge,
    }

    private struct TraceState
    {
        public bool South;
        public int Crossings;
        public double UStop;
        public bool HasDisc;
        public double DiscInner;
        public double DiscOuter;
        public bool ThroughPoles;
        public bool Equatorial;

        public readonly bool InDisc(double r) => r >= DiscInner && r <= DiscOuter;

        public readonly double Theta(double chi) => South ? Math.PI - chi : chi;
    }
}
