using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

internal enum StepOutcome
{
    Accepted,
    Retry,
    Underflow,
}

internal enum EventKind
{
    None,
    Escape,
    Horizon,
    Equator,
    Pole,
    DiscEdge,
}

/// <summary>What the ray has done so far beyond the integrator's own counts; builds the result.</summary>
internal struct RayProgress
{
    public bool South;
    public int Crossings;
    public int ExtraRejections;
    public double Mino;
    public readonly bool ThroughPoles;
    public readonly bool Equatorial;

    /// <summary>φ's jump at a pole passage (see <see cref="RayTracer.ThroughThePole"/>).</summary>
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
