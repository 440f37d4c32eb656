using System;
using System.Collections.Generic;

namespace GraviRayTrace.Scenes;

/// <summary>
/// A camera that stays where the control file's <c>key=value</c> lines put it (distance, inclination, viewAngle,
/// tilt, yaw, field of view), turning its azimuth by <see cref="SceneDescription.ViewAngleRate"/> degrees a second:
/// a still life, or a slow orbit, with no scene file at all. Any frame number is on the path.
/// </summary>
public sealed class FixedSceneGenerator : ISceneGenerator
{
    private static readonly string[] s_setsNothing = [];

    /// <inheritdoc />
    public string Name => "Fixed";

    /// <inheritdoc />
    public IReadOnlyList<string> Aliases { get; } = [typeof(FixedSceneGenerator).FullName!, nameof(FixedSceneGenerator)];

    /// <summary>Gets the keys it sets: none, so every camera field comes from the control file.</summary>
    public IReadOnlyCollection<string> PathKeys => s_setsNothing;

    /// <inheritdoc />
    public int FrameCount(double fps) => int.MaxValue;

    /// <inheritdoc />
    public SceneDescription Frame(SceneDescription baseScene, int frame, double fps)
    {
        ArgumentNullException.ThrowIfNull(baseScene);
        if (!(fps > 0) || !double.IsFinite(fps))
        {
            throw new ArgumentOutOfRangeException(nameof(fps), fps, "frames per second must be > 0");
        }

        ArgumentOutOfRangeException.ThrowIfNegative(frame);
        return baseScene.ViewAngleRate == 0 ? baseScene : baseScene with { ViewAngle = baseScene.ViewAngle + (baseScene.ViewAngleRate * (frame / fps)) };
    }
}
