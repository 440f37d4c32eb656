using System;
using System.Collections.Concurrent;
using System.Diagnostics.CodeAnalysis;
using System.IO;
using System.Linq;
using System.Reflection;
using System.Runtime.Loader;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Jobs;

/// <summary>
/// Line 1 of a control file, the camera path, in one of three forms: a built-in name (<c>DefaultPath</c>,
/// <c>Fixed</c>, or the 2015 assembly-qualified name); <c>Keyframes FILE</c>, a scene file relative to the control
/// file; or <c>Namespace.Type, Assembly</c>, a class implementing <see cref="ISceneGenerator"/> in
/// <c>Assembly.dll</c> beside the control file, loaded into its own <see cref="AssemblyLoadContext"/>.
/// </summary>
/// <remarks>
/// A generator assembly is code every worker runs with its own rights, so it is loaded only from the control
/// file's own folder (as textures are), and only when the line names it. Its load context shares GraviRayTrace.Core
/// (and the runtime) with the host, so the type implements the host's interface; its other dependencies are
/// resolved from its folder through its <c>.deps.json</c>. A loaded assembly is kept for the process: one worker
/// compiles the control file once per start, so it is loaded once.
/// </remarks>
public static class GeneratorLine
{
    /// <summary>The keyword of a scene file line.</summary>
    public const string KeyframesKeyword = "Keyframes";

    private static readonly ConcurrentDictionary<string, Assembly> s_loaded = new(StringComparer.Ordinal);

    /// <summary>Resolves line 1 of a control file.</summary>
    /// <param name="line">The line.</param>
    /// <param name="controlPath">The control file (for messages).</param>
    /// <param name="folder">Its folder.</param>
    /// <param name="allowOutside">Whether a scene file may lie outside the folder.</param>
    /// <param name="generators">The generators a name may name (<see cref="SceneGenerators.BuiltIn"/> by default).</param>
    /// <returns>The generator.</returns>
    /// <exception cref="ControlFileException">It names nothing that can be loaded.</exception>
    public static ISceneGenerator Resolve(ControlLine line, string controlPath, string folder, bool allowOutside, SceneGenerators? generators = null)
    {
        generators ??= SceneGenerators.BuiltIn;
        string text = line.Text.Trim();
        if (generators.Find(text) is ISceneGenerator known)
        {
            return known;
        }

        (string? sceneFile, string? typeName, string? assemblyName) = Forms(text);
        if (sceneFile is not null)
        {
            if (sceneFile.Length == 0)
            {
                throw ControlFileException.At(controlPath, line.Line, "Keyframes needs a scene file, for example 'Keyframes scenes/orbit.json'");
            }

            string full = Path.GetFullPath(Path.Combine(folder, RenderJob.Portable(sceneFile)));
            if (!allowOutside && RenderJob.OutsideProblem(folder, full, isFolder: false) is string outside)
            {
                throw ControlFileException.At(controlPath, line.Line, $"the scene file {outside}");
            }

            return new KeyframeSceneGenerator(SceneFile.Load(full));
        }

        if (typeName is not null)
        {
            return FromAssembly(typeName, assemblyName!, line, controlPath, folder, generators);
        }

        throw ControlFileException.At(controlPath, line.Line,
            $"unknown scene generator '{text}' (known: {string.Join(", ", generators.All.Select(g => g.Name))}; or 'Keyframes FILE.json'; or 'Namespace.Type, Assembly' for a generator in Assembly.dll beside the control file)");
    }

    /// <summary>The file line 1 names, if it names one: the scene file of <c>Keyframes FILE</c>, or the assembly.</summary>
    /// <param name="line">The line (already resolved, so well formed).</param>
    /// <param name="folder">The control file's folder.</param>
    /// <param name="generators">The generators a name may name (<see cref="SceneGenerators.BuiltIn"/> by default).</param>
    /// <returns>The full path, or null for a generator named by name.</returns>
    public static string? InputFile(ControlLine line, string folder, SceneGenerators? generators = null)
    {
        string text = line.Text.Trim();
        if ((generators ?? SceneGenerators.BuiltIn).Find(text) is not null)
        {
            return null;
        }

        (string? sceneFile, string? typeName, string? assemblyName) = Forms(text);
        return sceneFile is not null ? Path.GetFullPath(Path.Combine(folder, RenderJob.Portable(sceneFile)))
            : typeName is not null ? Path.GetFullPath(Path.Combine(folder, assemblyName + ".dll"))
            : null;
    }

    /// <summary>
    /// Line 1's two file-naming forms, read once for <see cref="Resolve"/> and <see cref="InputFile"/>:
    /// <c>Keyframes FILE</c> (any white space after the keyword, a tab typed in an editor too), or
    /// <c>Type, Assembly[, Version=..., ...]</c> (the assembly's simple name is the part before the next comma, as .NET
    /// writes an assembly-qualified name). Neither: all null.
    /// </summary>
    private static (string? SceneFile, string? TypeName, string? AssemblyName) Forms(string text)
    {
        if (text.StartsWith(KeyframesKeyword, StringComparison.OrdinalIgnoreCase) && (text.Length == KeyframesKeyword.Length || char.IsWhiteSpace(text[KeyframesKeyword.Length])))
        {
            return (text[KeyframesKeyword.Length..].Trim(), null, null);
        }

        int comma = text.IndexOf(',', StringComparison.Ordinal);
        if (comma <= 0)
        {
            return (null, null, null);
        }

        string assembly = text[(comma + 1)..];
        int next = assembly.IndexOf(',', StringComparison.Ordinal);
        return (null, text[..comma].Trim(), (next >= 0 ? assembly[..next] : assembly).Trim());
    }

    [UnconditionalSuppressMessage("Trimming", "IL2026", Justification = "Generator assemblies are loaded only by the untrimmed JIT builds graviray ships; a trimmed or native build refuses them with an error (PlatformNotSupportedException is caught).")]
    [UnconditionalSuppressMessage("Trimming", "IL2072", Justification = "As above: the type comes from an assembly loaded at run time, never trimmed.")]
    [UnconditionalSuppressMessage("Trimming", "IL2075", Justification = "As above.")]
    private static ISceneGenerator FromAssembly(string typeName, string assemblyName, ControlLine line, string controlPath, string folder, SceneGenerators generators)
    {
        if (assemblyName.Length == 0 || assemblyName.IndexOfAny(['/', '\\', ':']) >= 0 || assemblyName.Contains("..", StringComparison.Ordinal) || typeName.Length == 0)
        {
            throw ControlFileException.At(controlPath, line.Line, $"expected 'Namespace.Type, Assembly' with a plain assembly name (loaded from Assembly.dll beside the control file), not '{line.Text.Trim()}'");
        }

        string dll = Path.Combine(folder, assemblyName + ".dll");
        if (FileKinds.Of(dll, followLinks: true) is not (FileKind.Regular or FileKind.Missing) && FileKinds.InputProblem(dll) is string notAFile)
        {
            // A FIFO there would hang every command that reads the control file.
            throw ControlFileException.At(controlPath, line.Line, $"scene generator assembly {dll} {notAFile}");
        }

        if (!File.Exists(dll))
        {
            throw ControlFileException.At(controlPath, line.Line,
                $"scene generator assembly '{assemblyName}' not found: expected {dll} (the generator name is not one of {string.Join(", ", generators.All.Select(g => g.Name))})");
        }

        if (RenderJob.OutsideProblem(folder, Path.GetFullPath(dll), isFolder: false) is string outside)
        {
            throw ControlFileException.At(controlPath, line.Line, $"the generator assembly {outside}");
        }

        Assembly assembly;
        try
        {
            assembly = s_loaded.GetOrAdd(Path.GetFullPath(dll), path => new GeneratorLoadContext(path).LoadFromAssemblyPath(path));
        }
        catch (Exception e) when (e is BadImageFormatException or FileLoadException or IOException or PlatformNotSupportedException)
        {
            throw ControlFileException.At(controlPath, line.Line, $"{dll} cannot be loaded as a .NET assembly: {e.Message}");
        }

        Type? type = assembly.GetType(typeName, throwOnError: false);
        if (type is null)
        {
            string[] candidates = ExportedGenerators(assembly);
            throw ControlFileException.At(controlPath, line.Line,
                $"type '{typeName}' not found in {dll}" + (candidates.Length > 0 ? $" (its generators: {string.Join(", ", candidates)})" : " (it has no public ISceneGenerator class)"));
        }

        if (!typeof(ISceneGenerator).IsAssignableFrom(type) || type.IsAbstract || type.GetConstructor(Type.EmptyTypes) is null)
        {
            throw ControlFileException.At(controlPath, line.Line, $"type '{typeName}' in {dll} must be a concrete class implementing {typeof(ISceneGenerator).FullName} with a public parameterless constructor");
        }

        try
        {
            return (ISceneGenerator)Activator.CreateInstance(type)!;
        }
        catch (TargetInvocationException e) when (e.InnerException is TypeInitializationException t)
        {
            throw ControlFileException.At(controlPath, line.Line, $"the static constructor of '{typeName}' threw: {t.InnerException?.Message ?? t.Message}");
        }
        catch (TargetInvocationException e)
        {
            throw ControlFileException.At(controlPath, line.Line, $"the constructor of '{typeName}' threw: {e.InnerException?.Message ?? e.Message}");
        }
        catch (TypeInitializationException e)
        {
            throw ControlFileException.At(controlPath, line.Line, $"the static constructor of '{typeName}' threw: {e.InnerException?.Message ?? e.Message}");
        }
    }

    [UnconditionalSuppressMessage("Trimming", "IL2026", Justification = "Generator assemblies are loaded only by the untrimmed JIT builds graviray ships; a trimmed or native build refuses them with an error (PlatformNotSupportedException is caught).")]
    [UnconditionalSuppressMessage("Trimming", "IL2072", Justification = "As above: the type comes from an assembly loaded at run time, never trimmed.")]
    [UnconditionalSuppressMessage("Trimming", "IL2075", Justification = "As above.")]
    private static string[] ExportedGenerators(Assembly assembly)
    {
        try
        {
            return assembly.GetExportedTypes().Where(t => typeof(ISceneGenerator).IsAssignableFrom(t) && !t.IsAbstract).Select(t => t.FullName!).ToArray();
        }
        catch (ReflectionTypeLoadException)
        {
            return [];
        }
    }

    /// <summary>Loads a generator and its own dependencies from its folder; shares what the host has loaded.</summary>
    private sealed class GeneratorLoadContext(string path) : AssemblyLoadContext("graviray generator " + Path.GetFileName(path))
    {
        private readonly AssemblyDependencyResolver _resolver = new(path);

        [UnconditionalSuppressMessage("Trimming", "IL2026", Justification = "Generator assemblies are loaded only by the untrimmed JIT builds graviray ships; a trimmed or native build refuses them with an error (PlatformNotSupportedException is caught).")]
        [UnconditionalSuppressMessage("Trimming", "IL2072", Justification = "As above: the type comes from an assembly loaded at run time, never trimmed.")]
        [UnconditionalSuppressMessage("Trimming", "IL2075", Justification = "As above.")]
        protected override Assembly? Load(AssemblyName assemblyName)
        {
            // The host's own assemblies (GraviRayTrace.Core above all) come from the default context, so the
            // generator's ISceneGenerator and SceneDescription are the host's types.
            if (Default.Assemblies.Any(a => AssemblyName.ReferenceMatchesDefinition(a.GetName(), assemblyName)))
            {
                return null;
            }

            string? file = _resolver.ResolveAssemblyToPath(assemblyName);
            return file is null ? null : LoadFromAssemblyPath(file);
        }

        protected override IntPtr LoadUnmanagedDll(string unmanagedDllName)
        {
            string? file = _resolver.ResolveUnmanagedDllToPath(unmanagedDllName);
            return file is null ? IntPtr.Zero : LoadUnmanagedDllFromPath(file);
        }
    }
}
