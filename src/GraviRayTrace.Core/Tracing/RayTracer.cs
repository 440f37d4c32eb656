using System;
using System.Numerics;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// Traces one photon backward from the observer to its end: the horizon, the disc, or infinity.
/// </summary>
/// <remarks>
/// <para>One door: <see cref="Trace{TObserver}(in RayStart, in TraceBounds, in TraceSettings, ref TObserver)"/>
/// takes the physics-level start (constants and state) and the per-frame bounds; a <see cref="RayRequest"/> of the
/// <c>trace</c> contract is turned into those by <see cref="RayRequest.Start"/> and <see cref="RayRequest.Bounds"/>.</para>
/// <para>Stages, one function each: <see cref="Begin"/> sets up the integrator; <see cref="Advance"/> takes one
/// adaptive Cash-Karp step of <see cref="KerrPhotonSystem"/>; <see cref="FirstEvent"/> checks the trial step for
/// events, each located by Newton iteration on the step length from the state before it, to a thousandth of the
/// tolerance (see <see cref="EventSearch"/>; each iterate is a full Cash-Karp step, the last correction an Euler step
/// where that is as close (<see cref="EulerFinish"/>), the event function's derivative is its coordinate's own
/// momentum, named by an <see cref="EventCoordinate"/>), never by stepping past it; <see cref="OnEvent"/> ends the ray or carries it on.</para>
/// <para>Events: escape (u = 0), horizon (r = r+ (1 + margin), or, in renders, the capture radius once the ray is proven
/// to fall in: <see cref="TraceBounds.CaptureRadius"/>), equator crossing (χ = π/2: disc hit or
/// mirror χ → π - χ and count), pole passage for lambda = 0 rays (χ = 0: reflect χ → -χ, φ += π; see
/// <see cref="ThroughThePole"/> for rays that turn within a rounding error of it).
/// A step is capped at an eighth of the exact Mino-time polar period
/// (<see cref="PhotonConstants.MinoPolarPeriod"/>): crossings are half a period apart, so no step can
/// hold two of them, however close to the equator the polar turning point lies.</para>
/// <para>Step control: the plain factor, capped by the error's trend (Gustafsson's predictive control,
/// <see cref="StepControl.PredictiveGrowth"/>) on the rays proven to stay outside <see cref="PredictiveRadius"/>
/// (<see cref="StaysOutside"/>): their rejections fell from about 6 to 2 a ray, with landing errors within the measured
/// bounds; the near-critical rays, whose errors the cap let add up, keep the plain factor.</para>
/// <para>Nothing here allocates: the state and the integrator's stages are fixed-size values on the stack.</para>
/// </remarks>
public static partial class RayTracer
{
    private const double HalfPi = Math.PI / 2;

    /// <summary>The radius at which a ray counts as fallen in.</summary>
    /// <param name="spin">a.</param>
    /// <param name="settings">The settings.</param>
    /// <returns>r+ (1 + margin).</returns>
    public static double StopRadius(double spin, in TraceSettings settings) => StopRadiusOf(Kerr.OuterHorizon(spin), settings);

    /// <summary>The radius at which a ray counts as fallen in, from a metric made once per frame.</summary>
    /// <param name="metric">The metric (its horizon is cached).</param>
    /// <param name="settings">The settings.</param>
    /// <returns>r+ (1 + margin).</returns>
    public static double StopRadius(in KerrMetric metric, in TraceSettings settings) => StopRadiusOf(metric.OuterHorizon, settings);

    private static double StopRadiusOf(double outerHorizon, in TraceSettings settings) => outerHorizon * (1 + settings.HorizonMargin);

    /// <summary>Traces a ray of the <c>trace</c> contract (validate it first with <see cref="RayRequest.Validate"/>).</summary>
    /// <param name="request">The ray.</param>
    /// <param name="settings">Integrator settings; the request's own tolerance wins.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace(in RayRequest request, in TraceSettings settings)
    {
        NoRayObserver none = default;
        return Trace(request, settings, ref none);
    }

    /// <summary>Traces a ray of the <c>trace</c> contract, reporting its points.</summary>
    /// <typeparam name="TObserver">Receives points; a struct so the no-op one vanishes.</typeparam>
    /// <param name="request">The ray (see <see cref="RayRequest.Validate"/>).</param>
    /// <param name="settings">Integrator settings; the request's own tolerance wins.</param>
    /// <param name="observer">The observer.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace<TObserver>(in RayRequest request, in TraceSettings settings, ref TObserver observer)
        where TObserver : struct, IRayObserver
    {
        TraceSettings s = settings.WithTolerance(request.Tolerance);
        return Trace(request.Start(), request.Bounds(s), s, ref observer);
    }

    /// <summary>Traces a ray from its physics-level start.</summary>
    /// <param name="start">The start (see <see cref="ObserverPosition.Launch"/>).</param>
    /// <param name="bounds">The frame's horizon and disc.</param>
    /// <param name="settings">Integrator settings.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace(in RayStart start, in TraceBounds bounds, in TraceSettings settings)
    {
        NoRayObserver none = default;
        return Trace(start, bounds, settings, ref none);
    }

    /// <summary>Traces a ray from its physics-level start, reporting its points.</summary>
    /// <typeparam name="TObserver">Receives points; a struct so the no-op one vanishes.</typeparam>
    /// <param name="start">The start (see <see cref="ObserverPosition.Launch"/>).</param>
    /// <param name="bounds">The frame's horizon and disc.</param>
    /// <param name="settings">Integrator settings.</param>
    /// <param name="observer">The observer.</param>
    /// <returns>The result.</returns>
    public static RayResult Trace<TObserver>(in RayStart start, in TraceBounds bounds, in TraceSettings settings, ref TObserver observer)
        where TObserver : struct, IRayObserver
    {
        RayStart traced = ThroughThePole(start, out double poleTurn);
        var ray = new RayProgress(traced, bounds, poleTurn, settings.ToleranceFor(start));
        var integrator = Begin(traced, bounds, ray.Tolerance);
        integrator.Predictive = StaysOutside(traced);
        Report(ref observer, integrator.State, ray.South, ray.Mino);

        if (ray.Equatorial && bounds.HasDisc && bounds.InDisc(1 / traced.State[KerrPhotonSystem.U]))
        {
            // An in-plane observer inside the disc sees the disc at its own position.
            return ray.Finish(ref integrator, RayOutcome.Disc, HalfPi, 0, traced.Distance);
        }

        double stepCap = traced.Constants.MinoPolarPeriod() / 8;
        double h = integrator.InitialStep();
        while (true)
        {
            if (integrator.AcceptedSteps >= settings.MaxSteps)
            {
                return ray.Undetermined(ref integrator, UndeterminedReason.StepBudget);
            }

            // A trial that would reach infinity or the equator is aimed just past it (Aim).
            ref readonly KerrState y = ref integrator.State, f = ref integrator.Derivative;
            double aim = Aim(y[KerrPhotonSystem.U], y[KerrPhotonSystem.PU], f[KerrPhotonSystem.PU], y[KerrPhotonSystem.Chi], y[KerrPhotonSystem.PChi], f[KerrPhotonSystem.PChi], traced.Constants, ray.Equatorial, Math.Min(h, Math.Min(stepCap, TraceSettings.MaxStep)), out EventKind aimedAt);
            StepOutcome step = Advance(ref integrator, ref ray, ref h, Math.Min(stepCap, aim), out double hTaken);
            if (step == StepOutcome.Underflow)
            {
                return ray.Undetermined(ref integrator, UndeterminedReason.StepUnderflow);
            }

            if (step == StepOutcome.Retry)
            {
                continue;
            }

            EventKind kind = FirstEvent(ref integrator, ray, bounds, hTaken, ray.Tolerance, hTaken == aim ? aimedAt : EventKind.None, out double tEvent, out bool inProposal);
            if (kind == EventKind.None)
            {
                integrator.Commit();
                ray.Mino += hTaken;
                Report(ref observer, integrator.State, ray.South, ray.Mino);
                continue;
            }

            if (!inProposal)
            {
                integrator.StepExact(tEvent);
            }

            integrator.Commit();
            ray.Mino += tEvent;
            if (OnEvent(ref integrator, ref ray, ref observer, bounds, kind) is RayResult result)
            {
                return result;
            }
        }
    }

    /// <summary>
    /// How close to the pole, in radians, a polar turning point may lie before the ray is traced as the ray through
    /// the pole (lambda = 0) instead (<see cref="ThroughThePole"/>).
    /// </summary>
    public const double PoleSnap = 1e-12;

    /// <summary>
    /// The ray as traced: a ray whose polar turning point lies within <see cref="PoleSnap"/> of the pole, that is
    /// 0 &lt; |lambda| &lt;= PoleSnap sqrt(eta + a²) (near the pole Θ ≈ eta + a² - lambda² / χ²), is traced with
    /// lambda = 0, through the pole. Such a lambda is mostly a rounding error of 0 (a camera rolled by 45 degrees makes
    /// them along a diagonal of a square frame); its turn is too sharp for any step above <see cref="TraceSettings.MinStep"/>
    /// (the ray ended in a step underflow), while where it lands moves only linearly in lambda (measured: 8e-4 lambda in
    /// theta and 0.03 lambda in phi, at a = 0.9, r0 = 30, inclination 80), so by under 1e-12 here.
    /// </summary>
    /// <param name="start">The ray's start.</param>
    /// <param name="poleTurn">The azimuth's jump at each pole passage: π, or -π for a snapped ray with lambda &lt; 0 (the
    /// side it turns on, so the unwrapped φ of the <c>trace</c> contract stays on its branch).</param>
    /// <returns>The start, with lambda = 0 if snapped.</returns>
    private static RayStart ThroughThePole(in RayStart start, out double poleTurn)
    {
        PhotonConstants c = start.Constants;
        double lambda = c.Lambda, atPole = c.Eta + c.A2;
        poleTurn = Math.PI;
        if (lambda == 0 || !(atPole > 0) || !(Math.Abs(lambda) <= PoleSnap * Math.Sqrt(atPole)))
        {
            return start;
        }

        poleTurn = lambda < 0 ? -Math.PI : Math.PI;
        return start with { Constants = new PhotonConstants(c.Spin, 0, c.Eta) };
    }

    /// <summary>The start stage: the integrator at the ray's first state.</summary>
    private static CashKarpIntegrator<KerrPhotonSystem, KerrState> Begin(in RayStart start, in TraceBounds bounds, double tolerance)
    {
        var system = new KerrPhotonSystem(start.Constants, bounds.Metric);
        var control = new StepControl(tolerance, tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
        var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(system, control);
        integrator.Reset(start.State);
        return integrator;
    }

    /// <summary>The radius, M, outside which a ray proven to stay there gets the predictive step control.</summary>
    public const double PredictiveRadius = 10;

    /// <summary>
    /// Whether a ray is proven to stay outside <see cref="PredictiveRadius"/>, and so gets the predictive step control
    /// (<see cref="CashKarpIntegrator{TSystem, TState}.Predictive"/>): it starts outside, U(u) &gt; 0 from its start out
    /// to infinity (so it does not turn outward of its start), and U &lt; 0 at the radius (so it turns before it).
    /// </summary>
    /// <remarks>
    /// The rays it leaves out are those that come close: among them every near-critical ray, whose errors the plain
    /// control's rejections kept from adding up (with the predictive control everywhere, rays 1e-7 outside Bardeen's
    /// curve erred by 80 to 90 times the tolerance, against 19 to 22; README).
    /// </remarks>
    /// <param name="start">The ray's start.</param>
    /// <returns>True when proven.</returns>
    internal static bool StaysOutside(in RayStart start)
    {
        double u0 = start.State[KerrPhotonSystem.U], uLimit = 1 / PredictiveRadius;
        PhotonConstants c = start.Constants;
        return u0 >= 0 && u0 < uLimit && c.RadialPotential(uLimit) < 0 && c.RadialPotentialPositive(0, u0);
    }

    /// <summary>
    /// The step stage: an acceptable trial step in <c>Proposed</c>, or a retry with a quarter of the step when it
    /// jumped past a polar turning point, or underflow when no step is small enough.
    /// </summary>
    private static StepOutcome Advance(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, ref RayProgress ray, ref double h, double stepCap, out double hTaken)
    {
        if (!integrator.TryAdvance(ref h, stepCap, out hTaken))
        {
            return StepOutcome.Underflow;
        }

        if (integrator.Proposed[KerrPhotonSystem.Chi] < 0 && !ray.ThroughPoles)
        {
            // A ray with lambda != 0 turns before the pole; a step past it skipped the turning point.
            ray.ExtraRejections++;
            h = hTaken * 0.25;
            return h < TraceSettings.MinStep ? StepOutcome.Underflow : StepOutcome.Retry;
        }

        return StepOutcome.Accepted;
    }

    /// <summary>The event stage: what a committed event does. Returns the result when the ray ends there.</summary>
    private static RayResult? OnEvent<TObserver>(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, ref RayProgress ray, ref TObserver observer, in TraceBounds bounds, EventKind kind)
        where TObserver : struct, IRayObserver
    {
        ref readonly KerrState y = ref integrator.State;
        if (Ending(kind, ray, bounds, y) is (RayOutcome, double, double, double) end)
        {
            if (kind == EventKind.Escape)
            {
                // The observer's last point is at infinity.
                integrator.SetComponent(KerrPhotonSystem.U, 0);
            }

            Report(ref observer, integrator.State, ray.South, ray.Mino);
            return ray.Finish(ref integrator, end.Outcome, end.Theta, end.Phi, end.R);
        }

        switch (kind)
        {
            case EventKind.Equator:
            {
                Report(ref observer, integrator.State, ray.South, ray.Mino);
                double r = 1 / y[KerrPhotonSystem.U];
                if (bounds.HasDisc && bounds.InDisc(r))
                {
                    // The 2015 translucent disc (Ending took the opaque one): note the crossing and go on.
                    observer.OnDiscCrossing(r, y[KerrPhotonSystem.Phi]);
                }

                KerrState mirrored = y;
                CrossEquator(ref ray, ref mirrored);
                integrator.SetComponent(KerrPhotonSystem.Chi, mirrored[KerrPhotonSystem.Chi]);
                integrator.SetComponent(KerrPhotonSystem.PChi, mirrored[KerrPhotonSystem.PChi]);
                integrator.Refresh();
                return null;
            }

            default:
            {
                // The pole, for lambda = 0: the equations are odd in χ, so reflecting is exact; the azimuth jumps by pi.
                double chi = y[KerrPhotonSystem.Chi], pChi = y[KerrPhotonSystem.PChi], phi = y[KerrPhotonSystem.Phi];
                integrator.SetComponent(KerrPhotonSystem.Chi, Math.Abs(chi));
                integrator.SetComponent(KerrPhotonSystem.PChi, -pChi);
                integrator.SetComponent(KerrPhotonSystem.Phi, phi + ray.PoleTurn);
                integrator.Refresh();
                Report(ref observer, integrator.State, ray.South, ray.Mino);
                return null;
            }
        }
    }

    /// <summary>
    /// Where an event that ends the ray ends it, from the committed state: an escape, the horizon, a disc edge, or the
    /// equator on an opaque disc; null for an event the ray goes on from. The scalar loop and a packet lane share it.
    /// </summary>
    private static (RayOutcome Outcome, double Theta, double Phi, double R)? Ending(EventKind kind, in RayProgress ray, in TraceBounds bounds, in KerrState y) => kind switch
    {
        EventKind.Escape => (RayOutcome.Escaped, ray.Theta(y[KerrPhotonSystem.Chi]), y[KerrPhotonSystem.Phi], double.NaN),
        EventKind.Horizon => (RayOutcome.Horizon, double.NaN, double.NaN, double.NaN),
        EventKind.DiscEdge => (RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], 1 / y[KerrPhotonSystem.U]),
        EventKind.Equator when bounds.HasDisc && !bounds.Translucent && bounds.InDisc(1 / y[KerrPhotonSystem.U]) => (RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], 1 / y[KerrPhotonSystem.U]),
        _ => null,
    };

    /// <summary>Into the other hemisphere at an equator crossing: the same equations with χ measured from the other pole.</summary>
    private static void CrossEquator(ref RayProgress ray, ref KerrState y)
    {
        ray.Crossings++;
        ray.South = !ray.South;
        y[KerrPhotonSystem.Chi] = Math.PI - y[KerrPhotonSystem.Chi];
        y[KerrPhotonSystem.PChi] = -y[KerrPhotonSystem.PChi];
    }

    private static void Report<TObserver>(ref TObserver observer, in KerrState y, bool south, double mino)
        where TObserver : struct, IRayObserver
    {
        double u = y[KerrPhotonSystem.U];
        double chi = y[KerrPhotonSystem.Chi];
        observer.OnPoint(mino, u > 0 ? 1 / u : double.PositiveInfinity, south ? Math.PI - chi : chi, y[KerrPhotonSystem.Phi]);
    }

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
    private static void Consider(double t, bool stepped, EventKind candidate, ref EventKind kind, ref double tEvent, ref bool inProposal)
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
    /// What a step from u0 to (u1, chi1) crosses, from the coordinates alone (cheap): what <see cref="FirstEvent"/>
    /// then locates, and what the packet tracer tests to hand a lane to it.
    /// </summary>
    private readonly struct EventFlags
    {
        public readonly bool Escape, Horizon, Equator, Pole, OuterEdge, InnerEdge;
        public readonly double UOuter, UInner, UHorizon;

        public EventFlags(double u0, double u1, double chi1, in RayProgress ray, in TraceBounds bounds)
        {
            Escape = u1 <= 0;
            UHorizon = ray.UHorizon;
            Horizon = u1 >= UHorizon;
            Equator = !ray.Equatorial && chi1 >= HalfPi;
            Pole = ray.ThroughPoles && chi1 < 0;
            UOuter = 1 / bounds.DiscOuter;
            UInner = 1 / bounds.DiscInner;
            bool discEdges = ray.Equatorial && bounds.HasDisc;
            OuterEdge = discEdges && u0 < UOuter && u1 >= UOuter;
            InnerEdge = discEdges && u0 > UInner && u1 <= UInner;
        }

        public bool Any => Escape || Horizon || Equator || Pole || OuterEdge || InnerEdge;

        /// <summary>Gets the flagged candidates as bits, bit i for <see cref="Candidate"/>'s index i.</summary>
        public uint Candidates =>
            (Escape ? 1u : 0) | (Horizon ? 2u : 0) | (Equator ? 4u : 0) | (Pole ? 8u : 0) | (OuterEdge ? 16u : 0) | (InnerEdge ? 32u : 0);
    }

    /// <summary>
    /// FirstEvent's candidates in the order it considers them (the first located wins a tie; <see cref="EventFlags.Candidates"/>
    /// has a bit for each, in this order): the coordinate and target its search solves for, and the event.
    /// </summary>
    private static (EventCoordinate Coordinate, double Target, EventKind Kind) Candidate(int index, in EventFlags flags) => index switch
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
    /// How far off, per unit step, the Taylor root of <see cref="AimAt"/> may be estimated to lie and still be aimed at:
    /// beyond it the aimed trial would mostly end out of the Euler step's reach, and the search's step would be needed
    /// after all.
    /// </summary>
    private const double AimReach = 1e-3;

    /// <summary>
    /// How many trial steps ahead the linear estimate of the time to an event may put it for <see cref="Aim"/> to look
    /// closer (a cheap first test: the Taylor root is rarely inside the trial when the linear one is this far past it).
    /// </summary>
    private const double AimWindow = 1.25;

    /// <summary>
    /// The trial step aimed just past the escape or the equator crossing the ray would reach within the trial (the
    /// nearer, where both: <see cref="EscapeAim"/>, <see cref="CrossingAim"/>), or infinity (not aimed).
    /// </summary>
    /// <param name="u">u at the committed state.</param>
    /// <param name="pu">p_u there.</param>
    /// <param name="dpu">dp_u/dλ there.</param>
    /// <param name="chi">χ there.</param>
    /// <param name="pChi">p_χ there.</param>
    /// <param name="dpChi">dp_χ/dλ there.</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="equatorial">Whether the ray stays in the equatorial plane (it never crosses it).</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <param name="aimedAt">The event aimed at (<see cref="EventKind.None"/> when not aimed).</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    private static double Aim(double u, double pu, double dpu, double chi, double pChi, double dpChi, in PhotonConstants c, bool equatorial, double hTry, out EventKind aimedAt)
    {
        double escape = EscapeAim(u, pu, dpu, c, hTry);
        double crossing = equatorial ? double.PositiveInfinity : CrossingAim(chi, pChi, dpChi, c, hTry);
        aimedAt = crossing < escape ? EventKind.Equator : escape < double.PositiveInfinity ? EventKind.Escape : EventKind.None;
        return Math.Min(escape, crossing);
    }

    /// <summary>
    /// A trial step aimed just past infinity, where the ray would reach it within the trial (see <see cref="AimAt"/>):
    /// near infinity u'' = U'(u)/2 = u (U2 + 1.5 U3 u + 2 U4 u²) vanishes with u, so u is nearly linear in Mino time.
    /// </summary>
    /// <remarks>
    /// Only an outgoing ray whose linear estimate of the time to infinity, u / -p_u, is below <see cref="AimWindow"/> trials is
    /// considered (a test the packet makes on whole packets, with the same operations).
    /// </remarks>
    /// <param name="u">u at the committed state.</param>
    /// <param name="pu">p_u there (u').</param>
    /// <param name="dpu">dp_u/dλ there (u'', the derivative's component).</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    internal static double EscapeAim(double u, double pu, double dpu, in PhotonConstants c, double hTry)
    {
        if (!(u > 0 && pu < 0 && u + (AimWindow * hTry * pu) < 0))
        {
            return double.PositiveInfinity;
        }

        // u'' = g(u) = c1 u + c2 u² + c3 u³ (KerrPhotonSystem's dp_u), and u''' to u^(5) by the chain rule from g',
        // g'' and g''' = 6 c3.
        double c1 = c.U2, c2 = 1.5 * c.U3, c3 = 2 * c.U4;
        double slope = c1 + (u * ((2 * c2) + (3 * c3 * u)));
        double curve = (2 * c2) + (6 * c3 * u);
        double d3u = pu * slope;
        double d4u = (dpu * slope) + (pu * pu * curve);
        double d5u = (6 * c3 * pu * pu * pu) + (3 * curve * pu * dpu) + (slope * d3u);
        return AimAt(u, pu, dpu, d3u, d4u, d5u, hTry);
    }

    /// <summary>
    /// A trial step aimed just past the equator, where the ray would cross it within the trial (see <see cref="AimAt"/>):
    /// there χ'' = F(χ) = -a² sin χ cos χ + λ² cos χ / sin³ χ (the polar force, <see cref="PhotonConstants.PolarForce"/>)
    /// vanishes with cos χ, so χ is nearly linear in Mino time. F', F'' and F''' are its derivatives in χ:
    /// -a² (c² - s²) - λ² (s² + 3c²) / s⁴, 4a² s c + 4λ² c (2s² + 3c²) / s⁵ and 4a² (c² - s²) - 4λ² (2s⁴ + 15 s² c² + 15 c⁴) / s⁶.
    /// </summary>
    /// <remarks>
    /// Only a ray moving toward the equator (χ measured from the nearer pole, so p_χ &gt; 0) whose linear estimate of the
    /// time to it, (π/2 - χ) / p_χ, is below <see cref="AimWindow"/> trials is considered (a test the packet makes on whole packets).
    /// </remarks>
    /// <param name="chi">χ at the committed state.</param>
    /// <param name="pChi">p_χ there (χ').</param>
    /// <param name="dpChi">dp_χ/dλ there (χ'' = F(χ), the derivative's component).</param>
    /// <param name="c">The ray's constants.</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    internal static double CrossingAim(double chi, double pChi, double dpChi, in PhotonConstants c, double hTry)
    {
        double psi = chi - HalfPi;
        if (!(pChi > 0 && psi < 0 && psi + (AimWindow * hTry * pChi) > 0))
        {
            return double.PositiveInfinity;
        }

        (double sin, double cos) = DetMath.SinCos(chi);
        double s2 = sin * sin, c2 = cos * cos;
        double f1 = -c.A2 * (c2 - s2), f2 = 4 * c.A2 * sin * cos, f3 = 4 * c.A2 * (c2 - s2);
        if (c.Lambda2 != 0)
        {
            // As the polar force: the λ² terms are exactly 0 for λ = 0 (finite at the pole).
            double inverseS2 = 1 / s2, inverseS4 = inverseS2 * inverseS2;
            f1 -= c.Lambda2 * (s2 + (3 * c2)) * inverseS4;
            f2 += 4 * c.Lambda2 * cos * ((2 * s2) + (3 * c2)) * inverseS4 / sin;
            f3 -= 4 * c.Lambda2 * ((2 * s2 * s2) + (15 * s2 * c2) + (15 * c2 * c2)) * inverseS4 * inverseS2;
        }

        double d3 = f1 * pChi;
        double d4 = (f2 * pChi * pChi) + (f1 * dpChi);
        double d5 = (f3 * pChi * pChi * pChi) + (3 * f2 * pChi * dpChi) + (f1 * d3);
        return AimAt(psi, pChi, dpChi, d3, d4, d5, hTry);
    }

    /// <summary>
    /// The step at which an event coordinate's Taylor polynomial to fourth order meets its target, plus twice its
    /// estimated error (the fifth-order term and Newton's) so that the trial ends past it; else infinity (not aimed).
    /// </summary>
    /// <remarks>
    /// <para>Where the coordinate is nearly linear in Mino time (u near infinity, χ near the equator), its Taylor root is
    /// close: the trial then ends within reach of <see cref="AimedEvent"/>'s Euler step back to the event, and the event
    /// costs that one evaluation instead of a search's Cash-Karp step and an Euler step. An aim that falls short (the
    /// trial ends before the event) costs a step to it; one whose Euler step is too far takes the search as before:
    /// either way no event is located less closely.</para>
    /// <para>The root: the series reversion in powers of the linear root x = -g / g' (r_k = q_k / g', r2 x about a
    /// hundredth), then one Newton step, whose error is about r2 times its correction squared. Two divisions: this runs
    /// a few times a ray. The scalar tracer and a packet lane call it with the same numbers, so both aim alike.</para>
    /// </remarks>
    /// <param name="g">The coordinate minus its target, at the committed state.</param>
    /// <param name="d1">Its first derivative in Mino time (the momentum).</param>
    /// <param name="d2">Its second.</param>
    /// <param name="d3">Its third.</param>
    /// <param name="d4">Its fourth.</param>
    /// <param name="d5">Its fifth (for the error only).</param>
    /// <param name="hTry">The trial step the ray would take.</param>
    /// <returns>The aimed step, below <paramref name="hTry"/>, or infinity.</returns>
    private static double AimAt(double g, double d1, double d2, double d3, double d4, double d5, double hTry)
    {
        double inverse = 1 / d1;
        double q2 = 0.5 * d2, q3 = d3 * (1.0 / 6), q4 = d4 * (1.0 / 24);
        double x = -g * inverse, r2 = q2 * inverse, r3 = q3 * inverse, r4 = q4 * inverse;
        double r22 = r2 * r2;
        double t = x * (1 + (x * (-r2 + (x * (((2 * r22) - r3) + (x * ((5 * r2 * r3) - r4 - (5 * r22 * r2))))))));
        double value = g + (t * (d1 + (t * (q2 + (t * (q3 + (t * q4)))))));
        double rate = d1 + (t * ((2 * q2) + (t * ((3 * q3) + (t * 4 * q4)))));
        double correction = value / rate;
        t -= correction;

        // The fifth-order Taylor term, as an error in the time (over the coordinate's rate), and Newton's (twice its
        // estimate).
        double t2 = t * t;
        double error = (Math.Abs(d5) * (1.0 / 120) * t2 * t2 * t * Math.Abs(inverse)) + (2 * Math.Abs(r2) * correction * correction);
        if (!(t > 0) || !(error <= AimReach * t))
        {
            return double.PositiveInfinity;
        }

        double aim = t + (2 * error) + (1e-12 * t);
        return aim < hTry ? aim : double.PositiveInfinity;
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
    private static bool AimedEvent(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, in KerrState trial, EventCoordinate coordinate, double target, double hTaken, double tolerance, out double t)
    {
        // f at the trial's end itself: a candidate before this one (the horizon's, say) may have searched, and left
        // its own last step in the proposal.
        KerrState derivative = default;
        integrator.EvaluateAt(trial, ref derivative);
        int x = coordinate.Coordinate, p = coordinate.Momentum;
        double delta = -(trial[x] - target) / trial[p];
        t = hTaken + delta;
        if (EulerFinish(integrator.State, integrator.Derivative, trial, derivative, p, hTaken, delta, tolerance, out KerrState located))
        {
            integrator.Propose(located);
            return true;
        }

        return false;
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
    /// is small enough, <see cref="EulerFinish"/> takes it as an Euler step instead of a further Cash-Karp step). The
    /// error that leaves in the state is the correction times the state's rate, a thousandth of what the step itself
    /// may err by; the event handlers set or reflect the located component exactly, so they need no particular side of
    /// the root.</para>
    /// <para>Invariant: g has the sign of gLo at lo and the other sign at hi (the bracket from the trial step).</para>
    /// </remarks>
    private struct EventSearch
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

    private enum StepOutcome
    {
        Accepted,
        Retry,
        Underflow,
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

    /// <summary>What the ray has done so far beyond the integrator's own counts; builds the result.</summary>
    private struct RayProgress
    {
        public bool South;
        public int Crossings;
        public int ExtraRejections;
        public double Mino;
        public readonly bool ThroughPoles;
        public readonly bool Equatorial;

        /// <summary>φ's jump at a pole passage (see <see cref="ThroughThePole"/>).</summary>
        public readonly double PoleTurn;

        /// <summary>The ray's own tolerance (<see cref="TraceSettings.ToleranceFor"/>).</summary>
        public readonly double Tolerance;

        /// <summary>The u of the horizon event (<see cref="TraceBounds.HorizonU"/>).</summary>
        public readonly double UHorizon;

        public RayProgress(in RayStart start, in TraceBounds bounds, double poleTurn, double tolerance)
        {
            PoleTurn = poleTurn;
            Tolerance = tolerance;
            UHorizon = bounds.HorizonU(start.Constants, start.Distance);
            South = start.South;
            ThroughPoles = start.Constants.Lambda == 0;
            Equatorial = start.Equatorial;
        }

        public readonly double Theta(double chi) => South ? Math.PI - chi : chi;

        public readonly RayResult Undetermined(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, UndeterminedReason reason) =>
            Build(ref integrator, RayOutcome.Undetermined, double.NaN, double.NaN, double.NaN, reason);

        public readonly RayResult Finish(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, RayOutcome outcome, double theta, double phi, double r) =>
            Build(ref integrator, outcome, theta, phi, r, UndeterminedReason.None);

        /// <summary><see cref="Finish(ref CashKarpIntegrator{KerrPhotonSystem, KerrState}, RayOutcome, double, double, double)"/> from the integrator's counts as a packet lane holds them.</summary>
        public readonly RayResult Finish(RayOutcome outcome, double theta, double phi, double r, int accepted, int rejected, long evaluations, double maxProjection) =>
            new(outcome, theta, phi, r, Crossings, accepted, rejected + ExtraRejections, evaluations, maxProjection, Mino, UndeterminedReason.None);

        private readonly RayResult Build(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, RayOutcome outcome, double theta, double phi, double r, UndeterminedReason reason) =>
            new(outcome, theta, phi, r, Crossings, integrator.AcceptedSteps, integrator.RejectedSteps + ExtraRejections,
                integrator.Evaluations, integrator.MaxProjection, Mino, reason);
    }
}
