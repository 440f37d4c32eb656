using System;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Scenes;

/// <summary>
/// Everything that fixes one frame: the 2015 program's camera fields with their meaning, and what a scene
/// needs beyond them (spin, disc, field of view, textures, effects, tolerance).
/// </summary>
public sealed record SceneDescription
{
    /// <summary>Gets the camera's Boyer-Lindquist radius r (2015: ViewDistance).</summary>
    public double ViewDistance { get; init; } = 30;

    /// <summary>Gets the camera's polar angle from the spin axis, degrees (2015: ViewInclination).</summary>
    public double ViewInclination { get; init; } = 80;

    /// <summary>Gets the camera's azimuth, degrees (2015: ViewAngle).</summary>
    public double ViewAngle { get; init; }

    /// <summary>Gets the camera's roll about its line of sight, degrees (2015: CameraTilt).</summary>
    public double CameraTilt { get; init; }

    /// <summary>
    /// Gets the inverse zoom of the 2015 program: the horizontal half-angle at the image edge is
    /// 0.02 * ViewDistance / CameraAperture radians, unless <see cref="FieldOfView"/> is set.
    /// </summary>
    public double CameraAperture { get; init; } = 1;

    /// <summary>Gets the sideways look, in fractions of the image width (2015: CameraYaw).</summary>
    public double CameraYaw { get; init; }

    /// <summary>Gets an explicit horizontal field of view in degrees; overrides <see cref="CameraAperture"/>.</summary>
    public double? FieldOfView { get; init; } = 80;

    /// <summary>Gets the spin a of the hole, -1 &lt; a &lt; 1.</summary>
    public double Spin { get; init; } = 0.9;

    /// <summary>Gets the disc's inner radius; null means the ISCO of the disc's own sense of rotation.</summary>
    public double? DiscInner { get; init; }

    /// <summary>Gets the disc's outer radius.</summary>
    public double DiscOuter { get; init; } = 20;

    /// <summary>Gets a value indicating whether the disc orbits against the hole's rotation.</summary>
    public bool CounterRotatingDisc { get; init; }

    /// <summary>Gets the sky texture file; null means the shipped default.</summary>
    public string? SkyTexture { get; init; }

    /// <summary>Gets the disc texture file; null means the shipped default.</summary>
    public string? DiscTexture { get; init; }

    /// <summary>Gets the effects switched on.</summary>
    public Effects Effects { get; init; } = Effects.Sky | Effects.Disc;

    /// <summary>Gets the temperature of the hottest disc ring for the blackbody style, kelvin.</summary>
    public double DiscTemperature { get; init; } = 10_000;

    /// <summary>Gets the integrator tolerance.</summary>
    public double Tolerance { get; init; } = TraceSettings.DefaultTolerance;

    /// <summary>Gets the horizontal half-angle of the view, radians.</summary>
    public double HalfFieldOfView => FieldOfView is double fov ? fov * Math.PI / 360 : 0.02 * ViewDistance / CameraAperture;

    /// <summary>Gets the disc's inner radius: the ISCO of its sense of rotation unless set.</summary>
    public double EffectiveDiscInner => DiscInner ?? Kerr.Isco(Spin, prograde: !CounterRotatingDisc);

    /// <summary>Checks every field; returns the first problem with the field's name.</summary>
    /// <returns>Null when the scene can be rendered.</returns>
    public (string Field, string Message)? Validate()
    {
        if (Kerr.ValidateSpin(Spin) is string spinError)
        {
            return ("Spin", spinError);
        }

        double stop = RayTracer.StopRadius(Spin, TraceSettings.Default);
        if (!double.IsFinite(ViewDistance) || ViewDistance <= stop)
        {
            return ("ViewDistance", FormattableString.Invariant($"must be a finite radius outside the horizon (r+ = {Kerr.OuterHorizon(Spin):R})"));
        }

        if (!double.IsFinite(ViewInclination) || ViewInclination < 0 || ViewInclination > 180)
        {
            return ("ViewInclination", "must be a number of degrees in [0, 180]");
        }

        if (!double.IsFinite(ViewAngle))
        {
            return ("ViewAngle", "must be a finite number of degrees");
        }

        if (!double.IsFinite(CameraTilt))
        {
            return ("CameraTilt", "must be a finite number of degrees");
        }

        if (!double.IsFinite(CameraYaw) || Math.Abs(CameraYaw) > 10)
        {
            return ("CameraYaw", "must be a number of image widths in [-10, 10]");
        }

        if (FieldOfView is double fov && (!double.IsFinite(fov) || fov <= 0 || fov >= 180))
        {
            return ("FieldOfView", "must be a number of degrees in (0, 180)");
        }

        if (FieldOfView is null && (!double.IsFinite(CameraAperture) || CameraAperture <= 0 || HalfFieldOfView >= Math.PI / 2))
        {
            return ("CameraAperture", "must be > 0 and give a field of view below 180 degrees (0.02 * ViewDistance / CameraAperture < pi/2)");
        }

        if (DiscInner is double inner && (!double.IsFinite(inner) || inner < 0))
        {
            return ("DiscInner", "must be a finite radius >= 0");
        }

        if (!double.IsFinite(DiscOuter) || DiscOuter < 0)
        {
            return ("DiscOuter", "must be a finite radius >= 0");
        }

        if ((Effects & Effects.Disc) != 0 && EffectiveDiscInner >= DiscOuter)
        {
            return ("DiscInner", FormattableString.Invariant($"the disc's inner radius ({EffectiveDiscInner:R}) must be below its outer radius ({DiscOuter:R})"));
        }

        if (!double.IsFinite(DiscTemperature) || DiscTemperature < 500 || DiscTemperature > 1e6)
        {
            return ("DiscTemperature", "must be in [500, 1e6] kelvin");
        }

        if (!(Tolerance >= RayRequest.MinTolerance && Tolerance <= RayRequest.MaxTolerance))
        {
            return ("Tolerance", FormattableString.Invariant($"must be in [{RayRequest.MinTolerance:R}, {RayRequest.MaxTolerance:R}]"));
        }

        return null;
    }
}
