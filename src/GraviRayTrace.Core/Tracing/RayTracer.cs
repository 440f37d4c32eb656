using System;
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
/// <para>Files, a stage each: this one the loop, its start, step and event handling; RayTracer.Events.cs event
/// location; RayTracer.Aim.cs the aim; RayTracer.Packet.cs the door to the packet tracer (<see cref="PacketTracer{TLanes}"/>),
/// which runs this code's arithmetic (<see cref="KerrEquations"/>, <see cref="CashKarpStages"/>, <see cref="EventMasks{T}"/>)
/// on sixteen rays at once.</para>
/// <para>One spin per ray: a start and bounds of different spins are refused (<see cref="KerrPhotonSystem.CheckSpin"/>).</para>
/// </remarks>
public static partial class RayTracer
{
    /// <summary>π/2: the equator in χ.</summary>
    internal const double HalfPi = Math.PI / 2;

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
    internal static RayStart ThroughThePole(in RayStart start, out double poleTurn)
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
    internal static CashKarpIntegrator<KerrPhotonSystem, KerrState> Begin(in RayStart start, in TraceBounds bounds, double tolerance)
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

        if (SkippedTurn(integrator.Proposed[KerrPhotonSystem.Chi], ray))
        {
            // A ray with lambda != 0 turns before the pole; a step past it skipped the turning point.
            ray.ExtraRejections++;
            h = hTaken * 0.25;
            return h < TraceSettings.MinStep ? StepOutcome.Underflow : StepOutcome.Retry;
        }

        return StepOutcome.Accepted;
    }

    /// <summary>Whether a trial step jumped past a polar turning point (<see cref="EventMasks{T}.SkippedTurn"/>, on one lane).</summary>
    internal static bool SkippedTurn(double chi1, in RayProgress ray) => Lane1.IsSet(EventMasks<Lane1>.SkippedTurn(chi1, Lane1.Mask(ray.ThroughPoles)));

    /// <summary>The event stage: what a committed event does. Returns the result when the ray ends there.</summary>
    internal static RayResult? OnEvent<TObserver>(ref CashKarpIntegrator<KerrPhotonSystem, KerrState> integrator, ref RayProgress ray, ref TObserver observer, in TraceBounds bounds, EventKind kind)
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
    internal static (RayOutcome Outcome, double Theta, double Phi, double R)? Ending(EventKind kind, in RayProgress ray, in TraceBounds bounds, in KerrState y) => kind switch
    {
        EventKind.Escape => (RayOutcome.Escaped, ray.Theta(y[KerrPhotonSystem.Chi]), y[KerrPhotonSystem.Phi], double.NaN),
        EventKind.Horizon => (RayOutcome.Horizon, double.NaN, double.NaN, double.NaN),
        EventKind.DiscEdge => (RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], 1 / y[KerrPhotonSystem.U]),
        EventKind.Equator when bounds.HasDisc && !bounds.Translucent && bounds.InDisc(1 / y[KerrPhotonSystem.U]) => (RayOutcome.Disc, HalfPi, y[KerrPhotonSystem.Phi], 1 / y[KerrPhotonSystem.U]),
        _ => null,
    };

    /// <summary>Into the other hemisphere at an equator crossing: the same equations with χ measured from the other pole.</summary>
    internal static void CrossEquator(ref RayProgress ray, ref KerrState y)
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
}
