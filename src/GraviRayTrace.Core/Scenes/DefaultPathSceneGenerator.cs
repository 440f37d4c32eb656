using System;
using System.Collections.Generic;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Scenes;

/// <summary>
/// The 2015 program's camera path, a slow spiral in toward the hole that settles at the end:
/// t = frame / fps, r = 600 - 2.53 t, phi = 3 t degrees, calm = ((600 - r) / 575)^20,
/// theta = 84 + 8 sin(phi)(1 - calm) + 3 calm, aperture = 24/500 r + 3.2, tilt = 8 cos(phi)(1 - calm), yaw = calm.
/// It ends at r = 25 (t = 575 / 2.53 s), before the camera reaches the horizon. The field of view comes from the
/// aperture (the 2015 framing), so the base scene's explicit field of view is dropped.
/// </summary>
public sealed class DefaultPathSceneGenerator : ISceneGenerator
{
    private const double StartRadius = 600;
    private const double EndRadius = 25;
    private const double Speed = 2.53;

    /// <inheritdoc />
    public string Name => "DefaultPath";

    /// <inheritdoc />
    public IReadOnlyList<string> Aliases { get; } =
    [
        "GraviRayTraceSharp.Scene.DefaultPathSceneGenerator, GraviRayTraceSharp",
        "GraviRayTraceSharp.Scene.DefaultPathSceneGenerator",
        typeof(DefaultPathSceneGenerator).FullName!,
        nameof(DefaultPathSceneGenerator),
    ];

    /// <inheritdoc />
    public int FrameCount(double fps) => (int)Math.Floor((StartRadius - EndRadius) / Speed * fps) + 1;

    /// <inheritdoc />
    public SceneDescription Frame(SceneDescription baseScene, int frame, double fps)
    {
        ArgumentNullException.ThrowIfNull(baseScene);
        if (!(fps > 0) || !double.IsFinite(fps))
        {
            throw new ArgumentOutOfRangeException(nameof(fps), fps, "frames per second must be > 0");
        }

        if (frame < 0 || frame >= FrameCount(fps))
        {
            throw new ArgumentOutOfRangeException(nameof(frame), frame, $"the path has frames 0 to {FrameCount(fps) - 1} at {fps} fps");
        }

        double t = frame / fps;
        double r = StartRadius - (Speed * t);
        double phiDegrees = 3 * t;
        double calm = Pow20((StartRadius - r) / (StartRadius - EndRadius));
        (double sinPhi, double cosPhi) = DetMath.SinCosPi(phiDegrees / 180);
        return baseScene with
        {
            ViewDistance = r,
            ViewAngle = phiDegrees,
            ViewInclination = 84 + (8 * sinPhi * (1 - calm)) + (3 * calm),
            CameraAperture = (24.0 / 500 * r) + 3.2,
            CameraTilt = 8 * cosPhi * (1 - calm),
            CameraYaw = calm,
            FieldOfView = null,
        };
    }

    private static double Pow20(double x)
    {
        double x2 = x * x, x4 = x2 * x2, x5 = x4 * x, x10 = x5 * x5;
        return x10 * x10;
    }
}
