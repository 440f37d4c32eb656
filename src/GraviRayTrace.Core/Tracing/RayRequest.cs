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
    /// <summary>Smallest accepted tolerance.</summary>
    public const double MinTolerance = 1e-14;

    /// <summary>Largest accepted tolerance.</summary>
    public const double MaxTolerance = 1e-2;

    /// <summary>Gets a value indicating whether the scene has a disc.</summary>
    public bool HasDisc => DiscInner.HasValue || DiscOuter.HasValue;

    /// <summary>Gets the disc's inner radius (default: the prograde ISCO).</summary>
    public double EffectiveDiscInner => DiscInner ?? Kerr.Isco(Spin, prograde: true);

    /// <summary>Gets the disc's outer radius (default: infinity).</summary>
    public double EffectiveDiscOuter => DiscOuter ?? double.PositiveInfinity;

    /// <summary>The <c>graviray trace</c> command that traces exactly this ray (numbers round-trip).</summary>
    /// <returns>The command line.</returns>
    public string ToCommandLine()
    {
        var text = new System.Text.StringBuilder(FormattableString.Invariant(
            $"graviray trace --spin {Spin:R} --distance {Distance:R} --inclination {InclinationDegrees:R} --alpha {Alpha:R} --beta {Beta:R}"));
        if (DiscInner is double inner)
        {
            text.Append(FormattableString.Invariant($" --disc-inner {inner:R}"));
        }

        if (DiscOuter is double outer)
        {
            text.Append(FormattableString.Invariant($" --disc-outer {outer:R}"));
        }

        if (Tolerance is double tolerance)
        {
            text.Append(FormattableString.Invariant($" --tolerance {tolerance:R}"));
        }

        return text.ToString();
    }

    /// <summary>
    /// Checks the request. The first problem found is returned with the name of the field at fault.
    /// </summary>
    /// <param name="settings">The settings the ray would be traced with (for the horizon margin).</param>
    /// <returns>Null when the ray can be traced, else (field, message).</returns>
    public (string Field, string Message)? Validate(in TraceSettings settings)
    {
        string? spinError = Kerr.ValidateSpin(Spin);
        if (spinError is not null)
        {
            return ("spin", spinError);
        }

        if (!double.IsFinite(InclinationDegrees) || InclinationDegrees < 0 || InclinationDegrees > 180)
        {
            return ("inclination", "inclination must be a number of degrees in [0, 180]");
        }

        if (!double.IsFinite(Alpha))
        {
            return ("alpha", "alpha must be a finite number");
        }

        if (!double.IsFinite(Beta))
        {
            return ("beta", "beta must be a finite number");
        }

        double stop = RayTracer.StopRadius(Spin, settings);
        if (!double.IsFinite(Distance) || !(Distance > stop))
        {
            return ("distance", FormattableString.Invariant(
                $"distance must be a finite radius outside the horizon (r+ = {Kerr.OuterHorizon(Spin):R}; the tracer stops at {stop:R})"));
        }

        if (DiscInner is double inner && (!double.IsFinite(inner) || inner < 0))
        {
            return ("discInner", "discInner must be a finite radius >= 0");
        }

        if (DiscOuter is double outer && (double.IsNaN(outer) || outer < 0))
        {
            return ("discOuter", "discOuter must be a radius >= 0");
        }

        if (HasDisc && EffectiveDiscInner > EffectiveDiscOuter)
        {
            return ("discInner", FormattableString.Invariant(
                $"discInner ({EffectiveDiscInner:R}) must not exceed discOuter ({EffectiveDiscOuter:R})"));
        }

        if (Tolerance is double tol && (!double.IsFinite(tol) || tol < MinTolerance || tol > MaxTolerance))
        {
            return ("tolerance", FormattableString.Invariant($"tolerance must be in [{MinTolerance:R}, {MaxTolerance:R}]"));
        }

        RayGeometry geometry = RayGeometry.Create(this);
        if (!(geometry.Constants.RadialPotential(1 / Distance) >= 0))
        {
            return ("beta", "no photon with these alpha, beta exists at r0: R(r0) < 0");
        }

        return null;
    }
}
