using System;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// One ray of the <c>trace</c> contract: an observer at r0 = <see cref="Distance"/>, theta0 =
/// <see cref="InclinationDegrees"/>, phi0 = 0, and Bardeen image-plane coordinates alpha, beta (in M).
/// </summary>
/// <param name="Spin">a, with |a| &lt; 1.</param>
/// <param name="Distance">r0, outside the horizon.</param>
/// <param name="InclinationDegrees">theta0 in degrees, 0 to 180.</param>
/// <param name="Alpha">Horizontal image coordinate; lambda = -alpha sin theta0.</param>
/// <param name="Beta">Vertical image coordinate; beta &gt; 0 starts toward the north pole.</param>
/// <param name="DiscInner">Inner disc radius; null means the prograde ISCO when a disc is present.</param>
/// <param name="DiscOuter">Outer disc radius; null means no disc unless <paramref name="DiscInner"/> is given (then infinite).</param>
/// <param name="Tolerance">Integrator tolerance, null for the default.</param>
public readonly record struct RayRequest(
    double Spin,
    double Distance,
    double InclinationDegrees,
    double Alpha,
    double Beta,
    double? DiscInner = null,
    double? DiscOuter = null,
    double? Tolerance = null)
{
    /// <summary>Gets a value indicating whether the scene has a disc.</summary>
    public bool HasDisc => DiscInner.HasValue || DiscOuter.HasValue;

    /// <summary>Gets the disc's inner radius (default: the prograde ISCO).</summary>
    public double EffectiveDiscInner => DiscInner ?? Kerr.Isco(Spin, prograde: true);

    /// <summary>Gets the disc's outer radius (default: infinity).</summary>
    public double EffectiveDiscOuter => DiscOuter ?? double.PositiveInfinity;

    /// <summary>The observer of this ray, with the quantities all its rays share.</summary>
    /// <returns>The observer.</returns>
    public ObserverPosition Observer() => new(Spin, Distance, InclinationDegrees);

    /// <summary>The physics-level start of this ray (no validation: see <see cref="Validate"/>).</summary>
    /// <returns>The start.</returns>
    public RayStart Start() => Observer().Launch(Alpha, Beta);

    /// <summary>The horizon and disc that end this ray.</summary>
    /// <param name="settings">The settings (for the horizon margin).</param>
    /// <returns>The bounds.</returns>
    public TraceBounds Bounds(in TraceSettings settings)
    {
        var metric = new KerrMetric(Spin);
        return new TraceBounds(metric, settings, HasDisc, DiscInner ?? metric.IscoPrograde, EffectiveDiscOuter);
    }

    /// <summary>
    /// Checks the request. The first problem found is returned with the name of the field at fault.
    /// </summary>
    /// <param name="settings">The settings the ray would be traced with (for the horizon margin).</param>
    /// <returns>Null when the ray can be traced, else (field, message).</returns>
    public (string Field, string Message)? Validate(in TraceSettings settings) => Prepare(settings, out _, out _);

    /// <summary>
    /// Checks the request and, when it can be traced, builds its start and bounds once (the tracer's input).
    /// </summary>
    /// <param name="settings">The settings the ray would be traced with (for the horizon margin).</param>
    /// <param name="start">The ray's start, when valid.</param>
    /// <param name="bounds">The ray's horizon and disc, when valid.</param>
    /// <returns>Null when the ray can be traced, else (field, message).</returns>
    public (string Field, string Message)? Prepare(in TraceSettings settings, out RayStart start, out TraceBounds bounds)
    {
        start = default;
        bounds = default;
        string? spinError = Kerr.ValidateSpin(Spin);
        if (spinError is not null)
        {
            return ("spin", spinError);
        }

        if (CheckInclination(InclinationDegrees) is string inclinationError)
        {
            return ("inclination", inclinationError);
        }

        if (!double.IsFinite(Alpha))
        {
            return ("alpha", "alpha must be a finite number");
        }

        if (!double.IsFinite(Beta))
        {
            return ("beta", "beta must be a finite number");
        }

        if (CheckDistance(Spin, Distance, settings) is string distanceError)
        {
            return ("distance", distanceError);
        }

        if (DiscInner is double inner && (!double.IsFinite(inner) || inner < 0))
        {
            return ("discInner", "discInner must be a finite radius >= 0");
        }

        if (DiscOuter is double outer && (double.IsNaN(outer) || outer < 0))
        {
            return ("discOuter", "discOuter must be a radius >= 0");
        }

        if (HasDisc && TraceBounds.CheckDisc(EffectiveDiscInner, EffectiveDiscOuter) is string discError)
        {
            return ("discInner", discError);
        }

        if (Tolerance is double tol && TraceSettings.CheckTolerance(tol) is string toleranceError)
        {
            return ("tolerance", toleranceError);
        }

        RayStart candidate = Start();
        if (!(candidate.Constants.RadialPotential(1 / Distance) >= 0))
        {
            return ("beta", "no photon with these alpha, beta exists at r0: R(r0) < 0");
        }

        start = candidate;
        bounds = Bounds(settings);
        return null;
    }

    /// <summary>The one range check of an observer's polar angle.</summary>
    /// <param name="degrees">θ0 in degrees.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckInclination(double degrees) =>
        double.IsFinite(degrees) && degrees >= 0 && degrees <= 180 ? null : "inclination must be a number of degrees in [0, 180]";

    /// <summary>The one range check of an observer's radius: finite and outside where the tracer stops.</summary>
    /// <param name="spin">a (valid).</param>
    /// <param name="distance">r0.</param>
    /// <param name="settings">The settings (for the horizon margin).</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckDistance(double spin, double distance, in TraceSettings settings)
    {
        double stop = RayTracer.StopRadius(spin, settings);
        return double.IsFinite(distance) && distance > stop && distance <= MaxDistance
            ? null
            : FormattableString.Invariant($"distance must be a radius outside the horizon (r+ = {Kerr.OuterHorizon(spin):R}; the tracer stops at {stop:R}) and at most {MaxDistance:0e0}");
    }

    /// <summary>
    /// The farthest observer: at 1e12 M the camera's metric terms ((r^2 + a^2)^2 ~ 1e48) and the constants of an
    /// 80-degree field (b^2 ~ 1e24) stay far inside double range with full precision, where at about 1e77 (r^2 + a^2)^2
    /// overflows and every pixel's constants become NaN.
    /// </summary>
    public const double MaxDistance = 1e12;
}
