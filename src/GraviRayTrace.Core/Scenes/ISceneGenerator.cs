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

/// <summary>
/// The scene generators a control file's first line may name by name: the built-in ones (<see cref="BuiltIn"/>), and
/// for a caller that has more (a test, an application hosting the library), a set of its own passed to the compile
/// (<see cref="With"/>). A value, not a registry: nothing process-wide changes. Generators in an assembly beside the
/// control file are named by type instead (<c>Namespace.Type, Assembly</c>).
/// </summary>
public sealed class SceneGenerators
{
    private readonly ISceneGenerator[] _generators;

    private SceneGenerators(ISceneGenerator[] generators)
    {
        _generators = generators;
    }

    /// <summary>Gets the built-in generators: DefaultPath (the 2015 camera path) and Fixed.</summary>
    public static SceneGenerators BuiltIn { get; } = new([new DefaultPathSceneGenerator(), new FixedSceneGenerator()]);

    /// <summary>Gets the keys of the camera's fields (the parameter table's keys of the 2015 camera fields and the field of view).</summary>
    public static IReadOnlyCollection<string> CameraKeys { get; } = ["distance", "inclination", "viewAngle", "cameraTilt", "cameraYaw", "cameraAperture", "fov"];

    /// <summary>Gets the generators of this set.</summary>
    public IReadOnlyList<ISceneGenerator> All => _generators;

    /// <summary>This set and more generators (found after these, so a built-in name keeps its generator).</summary>
    /// <param name="more">The generators to add.</param>
    /// <returns>A new set.</returns>
    public SceneGenerators With(params ISceneGenerator[] more)
    {
        ArgumentNullException.ThrowIfNull(more);
        return new SceneGenerators([.. _generators, .. more]);
    }

    /// <summary>Finds a generator by its name or an alias (case-insensitive, surrounding spaces ignored).</summary>
    /// <param name="name">The name.</param>
    /// <returns>The generator, or null.</returns>
    public ISceneGenerator? Find(string name)
    {
        ArgumentNullException.ThrowIfNull(name);
        string key = name.Trim();
        foreach (ISceneGenerator generator in _generators)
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
