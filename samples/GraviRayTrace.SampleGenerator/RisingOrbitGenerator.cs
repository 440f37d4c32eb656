using System;
using System.Collections.Generic;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Samples;

/// <summary>
/// A sample camera path: one slow turn around the hole at r = 30 in 24 seconds, rising from 60 degrees above the
/// disc to just below it (inclination 60 to 96), with a 50-degree field. Everything else (spin, disc, effects)
/// comes from the control file.
/// </summary>
public sealed class RisingOrbitGenerator : ISceneGenerator
{
    private const double Seconds = 24;

    /// <inheritdoc />
    public string Name => "RisingOrbit";

    /// <inheritdoc />
    public IReadOnlyList<string> Aliases => [];

    /// <inheritdoc />
    public int FrameCount(double fps) => (int)Math.Floor(Seconds * fps) + 1;

    /// <inheritdoc />
    public SceneDescription Frame(SceneDescription baseScene, int frame, double fps)
    {
        ArgumentNullException.ThrowIfNull(baseScene);
        double s = Math.Clamp(frame / fps / Seconds, 0, 1);

        // Smoothstep: the climb starts and ends gently.
        double ease = s * s * (3 - (2 * s));
        return baseScene with
        {
            ViewDistance = 30,
            ViewInclination = 60 + (36 * ease),
            ViewAngle = 360 * s,
            CameraTilt = 0,
            CameraYaw = 0,
            FieldOfView = 50,
        };
    }
}
