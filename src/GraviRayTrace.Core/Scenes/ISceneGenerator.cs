using System;
using System.Collections.Generic;

namespace GraviRayTrace.Scenes;

/// <summary>A camera path: the scene of each frame of an animation, from a base scene.</summary>
public interface ISceneGenerator
{
    /// <summary>Gets the short name (for example "DefaultPath").</summary>
    string Name { get; }

    /// <summary>Gets other names that select this generator (type names, the 2015 assembly-qualified name).</summary>
    IReadOnlyList<string> Aliases { get; }

    /// <summary>
    /// Gets the scene keys this path sets for each frame (of <see cref="SceneGenerators.CameraKeys"/>). A control
    /// file may set the others; one that sets a key the path sets is refused, since the path would overrule it.
    /// </summary>
    IReadOnlyCollection<string> PathKeys => SceneGenerators.CameraKeys;

    /// <summary>The number of frames of the path at a frame rate.</summary>
    /// <param name="fps">Frames per second, &gt; 0.</param>
    /// <returns>The frame count.</returns>
    int FrameCount(double fps);

    /// <summary>The scene of one frame.</summary>
    /// <param name="baseScene">Everything the path does not set (spin, disc, effects, textures, tolerance).</param>
    /// <param name="frame">The frame, 0 to FrameCount - 1.</param>
    /// <param name="fps">Frames per second.</param>
    /// <returns>The scene.</returns>
    SceneDescription Frame(SceneDescription baseScene, int frame, double fps);
}

/// <summary>Finds scene generators by name; a user adds one with <see cref="Register"/>.</summary>
public static class SceneGenerators
{
    private static readonly List<ISceneGenerator> s_generators = [new DefaultPathSceneGenerator(), new FixedSceneGenerator()];
    private static readonly object s_lock = new();

    /// <summary>Gets the keys of the camera's fields (the parameter table's keys of the 2015 camera fields and the field of view).</summary>
    public static IReadOnlyCollection<string> CameraKeys { get; } = ["distance", "inclination", "viewAngle", "cameraTilt", "cameraYaw", "cameraAperture", "fov"];

    /// <summary>Gets the registered generators.</summary>
    public static IReadOnlyList<ISceneGenerator> All
    {
        get
        {
            lock (s_lock)
            {
                return s_generators.ToArray();
            }
        }
    }

    /// <summary>Adds a generator.</summary>
    /// <param name="generator">The generator.</param>
    public static void Register(ISceneGenerator generator)
    {
        ArgumentNullException.ThrowIfNull(generator);
        lock (s_lock)
        {
            s_generators.Add(generator);
        }
    }

    /// <summary>Finds a generator by its name or an alias (case-insensitive, surrounding spaces ignored).</summary>
    /// <param name="name">The name.</param>
    /// <returns>The generator, or null.</returns>
    public static ISceneGenerator? Find(string name)
    {
        ArgumentNullException.ThrowIfNull(name);
        string key = name.Trim();
        foreach (ISceneGenerator generator in All)
        {
            if (generator.Name.Equals(key, StringComparison.OrdinalIgnoreCase))
            {
                return generator;
            }

            foreach (string alias in generator.Aliases)
            {
                if (alias.Equals(key, StringComparison.OrdinalIgnoreCase))
                {
                    return generator;
                }
            }
        }

        return null;
    }
}
