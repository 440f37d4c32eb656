using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Scenes;

/// <summary>
/// Everything that fixes one frame: the 2015 program's camera fields with their meaning, and what a scene
/// needs beyond them (spin, disc, field of view, textures, effects, tolerance).
/// </summary>
/// <remarks>
/// Each default is written here once; the parameter table (<c>Rendering.Parameters</c>) reads it from a new
/// instance, checks every field and the rules between them, and names the flag or key at fault.
/// </remarks>
public sealed record SceneDescription
{
    /// <summary>The default spin of every command.</summary>
    public const double DefaultSpin = 0.9;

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

    /// <summary>
    /// Gets a value indicating whether the aperture framing is the 2015 program's exactly: there the tangent of the
    /// half-angle, not the half-angle, is 0.02 * ViewDistance / CameraAperture, so its field is 3 to 6 % narrower
    /// along the 2015 path. Only used when <see cref="FieldOfView"/> is null.
    /// </summary>
    public bool Framing2015 { get; init; }

    /// <summary>Gets how fast the <c>Fixed</c> camera path turns the camera's azimuth, degrees per second.</summary>
    public double ViewAngleRate { get; init; }

    /// <summary>Gets an explicit horizontal field of view in degrees; overrides <see cref="CameraAperture"/>.</summary>
    public double? FieldOfView { get; init; } = 80;

    /// <summary>Gets the spin a of the hole, -1 &lt; a &lt; 1.</summary>
    public double Spin { get; init; } = DefaultSpin;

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

    /// <summary>
    /// Gets the integrator tolerance; null (the default) means the picture's own, from the frame's pixel size
    /// (<c>Rendering.PictureTolerance</c>).
    /// </summary>
    public double? Tolerance { get; init; }

    /// <summary>Gets the horizontal half-angle of the view, radians.</summary>
    public double HalfFieldOfView => FieldOfView is double fov ? fov * Math.PI / 360 : Framing2015 ? Math.Atan(ApertureRatio) : ApertureRatio;

    /// <summary>
    /// Gets the tangent of <see cref="HalfFieldOfView"/>, the image plane's half-width at unit distance: for the 2015
    /// framing exactly 0.02 r / A (the 2015 program put that ratio on its image plane), else from the deterministic
    /// sine and cosine, so every machine frames the same.
    /// </summary>
    public double TanHalfFieldOfView
    {
        get
        {
            if (FieldOfView is null && Framing2015)
            {
                return ApertureRatio;
            }

            (double sin, double cos) = DetMath.SinCos(HalfFieldOfView);
            return sin / cos;
        }
    }

    private double ApertureRatio => 0.02 * ViewDistance / CameraAperture;

    /// <summary>Gets the disc's inner radius: the ISCO of its sense of rotation unless set.</summary>
    public double EffectiveDiscInner => DiscInner ?? Kerr.Isco(Spin, prograde: !CounterRotatingDisc);
}
