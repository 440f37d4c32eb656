using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Threading;
using System.Threading.Tasks;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Jobs;

/// <summary>
/// A control file compiled once into what renders its frames: the scene generator, the base scene and render
/// settings (its header and <c>key=value</c> lines read through the parameter table, validated as a whole), and the
/// output folder. Every worker and <c>still --scene</c> take a frame's scene from <see cref="Frame"/>.
/// </summary>
public sealed class RenderJob
{
    private readonly ParameterValues _base;

    private RenderJob(string path, ISceneGenerator generator, string outputFolder, double fps, ParameterValues values)
    {
        Path = path;
        Generator = generator;
        OutputFolder = outputFolder;
        Fps = fps;
        _base = values;
    }

    /// <summary>Gets the control file's full path (for messages).</summary>
    public string Path { get; }

    /// <summary>Gets the scene generator.</summary>
    public ISceneGenerator Generator { get; }

    /// <summary>Gets the output folder's full path.</summary>
    public string OutputFolder { get; }

    /// <summary>Gets the frames per second of the camera path.</summary>
    public double Fps { get; }

    /// <summary>Gets the scene every frame starts from (textures resolved against the control file's folder).</summary>
    public SceneDescription BaseScene => _base.Scene;

    /// <summary>Gets the render settings of every frame (threads: all cores).</summary>
    public RenderSettings Render => _base.Render;

    /// <summary>Gets the line of the control file that gives the frame size (for messages).</summary>
    public int SizeLine { get; private init; }

    /// <summary>Gets the scene file or generator assembly line 1 names (full path), or null for a built-in path.</summary>
    public string? GeneratorFile { get; private init; }

    /// <summary>SHA-256 of scene files and generator assemblies, by path, size and time of writing.</summary>
    private static readonly System.Collections.Concurrent.ConcurrentDictionary<(string Path, long Length, long WriteTicks), byte[]> s_fileHashes = new();

    /// <summary>The setting that records the fingerprint <c>control init</c> and <c>control set</c> wrote.</summary>
    public const string FingerprintKey = "fingerprint";

    /// <summary>
    /// Gets the fingerprint of what makes the film's frames: the header lines, the settings and the bytes of the scene
    /// file or generator assembly (not the frame lines, not the textures' bytes). Twelve hex digits of SHA-256: the same
    /// on every machine of a farm, whatever path it reaches the share by.
    /// </summary>
    public string Fingerprint { get; private init; } = string.Empty;

    /// <summary>Gets the textures the file names: key, line and full path.</summary>
    public IReadOnlyList<(string Key, int Line, string File)> TextureLines { get; private init; } = [];

    /// <summary>
    /// Checks that the files the control file names for its frames are there and readable (the textures; the scene file
    /// and generator are read by the compile itself), so that a wrong name is an error of its line before any work,
    /// not a worker's failure later.
    /// </summary>
    /// <exception cref="ControlFileException">One is not: names the file, the line and the key.</exception>
    public void CheckInputs()
    {
        foreach ((string key, int line, string file) in TextureLines)
        {
            if (FileKinds.InputProblem(file) is string problem)
            {
                throw ControlFileException.At(Path, line, $"{key}: {file} {problem}");
            }
        }
    }

    /// <summary>Gets a value indicating whether the job was compiled trusting paths outside the control file's folder.</summary>
    public bool AllowOutside { get; private init; }

    /// <summary>Gets the generators line 1 was resolved among (a reload after control set resolves it among the same).</summary>
    public SceneGenerators Generators { get; private init; } = SceneGenerators.BuiltIn;

    /// <summary>
    /// The fingerprint of a control file as it stands (see <see cref="Fingerprint"/>), computed without compiling it.
    /// </summary>
    /// <param name="file">The file.</param>
    /// <param name="path">Its full path.</param>
    /// <returns>The fingerprint.</returns>
    public static string FingerprintOf(ControlFile file, string path)
    {
        ArgumentNullException.ThrowIfNull(file);
        ArgumentNullException.ThrowIfNull(path);
        string folder = System.IO.Path.GetDirectoryName(System.IO.Path.GetFullPath(path)) ?? ".";
        return Hash(file, GeneratorLine.InputFile(file.Header[0], folder));
    }

    /// <summary>The fingerprint the file declares (its <c>fingerprint=</c> line), or null.</summary>
    /// <param name="file">The file.</param>
    /// <returns>The declared fingerprint.</returns>
    public static string? DeclaredFingerprint(ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(file);
        return file.Settings.Where(s => s.Key == FingerprintKey).Select(s => s.Value).FirstOrDefault();
    }

    private static string Hash(ControlFile file, string? generatorFile)
    {
        using var hash = System.Security.Cryptography.IncrementalHash.CreateHash(System.Security.Cryptography.HashAlgorithmName.SHA256);
        var text = new System.Text.StringBuilder();
        foreach (ControlLine line in file.Header)
        {
            text.Append(line.Text).Append('\n');
        }

        foreach (ControlSetting setting in file.Settings.Where(s => s.Key != FingerprintKey))
        {
            text.Append(setting.Key).Append('=').Append(setting.Value).Append('\n');
        }

        hash.AppendData(System.Text.Encoding.UTF8.GetBytes(text.ToString()));
        if (generatorFile is not null)
        {
            try
            {
                // Every claim asks, under the lock: a generator assembly of megabytes is hashed once a version of it.
                var info = new FileInfo(generatorFile);
                (string, long, long) version = (info.FullName, info.Length, info.LastWriteTimeUtc.Ticks);
                byte[] digest = s_fileHashes.TryGetValue(version, out byte[]? known) ? known
                    : s_fileHashes[version] = System.Security.Cryptography.SHA256.HashData(FileKinds.ReadBounded(generatorFile, 256L << 20));
                hash.AppendData([0]);
                hash.AppendData(digest);
            }
            catch (Exception e) when (e is IOException or UnauthorizedAccessException)
            {
                hash.AppendData("missing"u8);
            }
        }

        return Convert.ToHexStringLower(hash.GetHashAndReset().AsSpan(0, 6));
    }

    /// <summary>Gets how the frames' PNGs are named.</summary>
    public FrameNaming FrameNames { get; private init; }

    /// <summary>The PNG file of a frame in an output folder.</summary>
    /// <param name="folder">The output folder.</param>
    /// <param name="frame">The frame.</param>
    /// <param name="naming">The naming.</param>
    /// <returns>The path.</returns>
    public static string FramePath(string folder, int frame, FrameNaming naming = FrameNaming.Frame) =>
        System.IO.Path.Combine(folder, naming == FrameNaming.Render
            ? string.Create(CultureInfo.InvariantCulture, $"render_{frame:D5}.png")
            : string.Create(CultureInfo.InvariantCulture, $"frame{frame:D5}.png"));

    /// <summary>Reads and compiles a control file.</summary>
    /// <param name="store">The store.</param>
    /// <param name="allowOutside">Let the file name an output folder and textures outside its own folder.</param>
    /// <param name="generators">The generators line 1 may name by name (<see cref="SceneGenerators.BuiltIn"/> by default).</param>
    /// <returns>The job.</returns>
    /// <exception cref="ControlFileException">A line is wrong: the message names the file, the line and the key.</exception>
    public static RenderJob Read(ControlStore store, bool allowOutside = false, SceneGenerators? generators = null)
    {
        ArgumentNullException.ThrowIfNull(store);
        return Compile(store.Read(), store.Path, allowOutside, generators);
    }

    /// <summary>
    /// Compiles a parsed control file: the header's generator, size, frame rate and quality, then every setting read
    /// for its form, then the whole scene validated once, so the result never depends on the order of the settings.
    /// </summary>
    /// <param name="file">The parsed file.</param>
    /// <param name="path">The control file's full path (relative paths start from its folder).</param>
    /// <param name="allowOutside">
    /// Let the file name an output folder and textures outside its own folder (or through a symbolic link). Off by
    /// default: whoever can write a shared control file could otherwise make every worker write PNGs anywhere it may
    /// write, or publish any image it may read as a texture.
    /// </param>
    /// <param name="generators">The generators line 1 may name by name (<see cref="SceneGenerators.BuiltIn"/> by default).</param>
    /// <returns>The job.</returns>
    /// <exception cref="ControlFileException">A line is wrong: the message names the file, the line and the key.</exception>
    public static RenderJob Compile(ControlFile file, string path, bool allowOutside = false, SceneGenerators? generators = null)
    {
        generators ??= SceneGenerators.BuiltIn;
        ArgumentNullException.ThrowIfNull(file);
        ArgumentNullException.ThrowIfNull(path);
        string folder = System.IO.Path.GetDirectoryName(System.IO.Path.GetFullPath(path)) ?? ".";
        ControlLine generatorLine = file.Header[0], outputLine = file.Header[1], sizeLine = file.Header[2], fpsLine = file.Header[3], qualityLine = file.Header[4];

        string[] size = sizeLine.Text.Split((char[]?)null, StringSplitOptions.RemoveEmptyEntries);
        if (size.Length != 2 || !int.TryParse(size[0], NumberStyles.None, CultureInfo.InvariantCulture, out int width)
            || !int.TryParse(size[1], NumberStyles.None, CultureInfo.InvariantCulture, out int height) || width < 1 || height < 1)
        {
            throw ControlFileException.At(path, sizeLine.Line, $"expected 'width height' as two whole numbers >= 1, not '{sizeLine.Text}'");
        }

        if (!double.TryParse(fpsLine.Text, NumberStyles.Float, CultureInfo.InvariantCulture, out double fps) || !(fps > 0) || !double.IsFinite(fps))
        {
            throw ControlFileException.At(path, fpsLine.Line, $"expected frames per second (a number > 0), not '{fpsLine.Text}'");
        }

        ISceneGenerator generator = GeneratorLine.Resolve(generatorLine, path, folder, allowOutside, generators);
        var values = new ParameterValues();
        if (Parameters.Quality.TryApply(values, qualityLine.Text) is string qualityError)
        {
            throw ControlFileException.At(path, qualityLine.Line, qualityError);
        }

        values.Render = values.Render with { Width = width, Height = height };
        var lines = new Dictionary<Parameter, ControlSetting>();

        // A generator is a user's code: what it answers is checked, not trusted (a null list would crash every command).
        IReadOnlyCollection<string> pathKeys;
        try
        {
            pathKeys = generator.PathKeys ?? throw ControlFileException.At(path, generatorLine.Line, $"the scene generator {generator.Name} gives no PathKeys (null); it must list the keys its path sets, or none");
        }
        catch (Exception e) when (e is not ControlFileException and not OutOfMemoryException)
        {
            throw ControlFileException.At(path, generatorLine.Line, $"the scene generator's PathKeys threw {e.GetType().Name}: {e.Message}");
        }

        foreach (ControlSetting setting in file.Settings)
        {
            if (setting.Key == FingerprintKey)
            {
                continue; // not a scene setting: what control init and control set last wrote the settings as
            }

            Parameter parameter = Parameters.ByKey(setting.Key) is { } p && (p.Use & ParameterUse.ControlFile) != 0
                ? p
                : throw ControlFileException.At(path, setting.Line, UnknownKey(setting.Key));
            if (pathKeys.Contains(parameter.Key))
            {
                throw ControlFileException.At(path, setting.Line, $"'{setting.Key}' is set for each frame by the camera path of {generator.Name} (line 1), so a setting would be overruled; the Fixed path and scene files without it take it from here");
            }

            if (lines.TryGetValue(parameter, out ControlSetting earlier))
            {
                throw ControlFileException.At(path, setting.Line, $"{setting.Key}: given twice (also on line {earlier.Line})");
            }

            lines[parameter] = setting;
            if (parameter.TryApply(values, setting.Value) is string error)
            {
                throw ControlFileException.At(path, setting.Line, $"{setting.Key}: {error}");
            }
        }

        if (Parameters.Validate(values) is { } problem)
        {
            // The line of the parameter at fault, else of the first other parameter of its rule that the file gives.
            ControlSetting? given = problem.Related.Prepend(problem.Parameter)
                .Select(p => lines.TryGetValue(p, out ControlSetting at) ? at : (ControlSetting?)null)
                .FirstOrDefault(s => s is not null);
            int line = given?.Line ?? (problem.Parameter == Parameters.Width ? sizeLine.Line : qualityLine.Line);
            throw ControlFileException.At(path, line, $"{problem.Parameter.Key}: {problem.Message}");
        }

        // Textures are named relative to the control file, so every machine of a farm finds the same files.
        values.Scene = values.Scene with
        {
            SkyTexture = values.Scene.SkyTexture is string sky ? System.IO.Path.GetFullPath(System.IO.Path.Combine(folder, Portable(sky))) : null,
            DiscTexture = values.Scene.DiscTexture is string disc ? System.IO.Path.GetFullPath(System.IO.Path.Combine(folder, Portable(disc))) : null,
        };
        string output = System.IO.Path.GetFullPath(System.IO.Path.Combine(folder, Portable(outputLine.Text)));
        if (!allowOutside)
        {
            Confine(path, folder, output, outputLine.Line, "the output folder", isFolder: true);
            foreach (Parameter texture in new Parameter[] { Parameters.SkyTexture, Parameters.DiscTexture })
            {
                if (lines.TryGetValue(texture, out ControlSetting at))
                {
                    Confine(path, folder, System.IO.Path.GetFullPath(System.IO.Path.Combine(folder, Portable(at.Value))), at.Line, texture.Key, isFolder: false);
                }
            }
        }

        string? generatorFile = GeneratorLine.InputFile(generatorLine, folder);
        return new RenderJob(path, generator, output, fps, values)
        {
            SizeLine = sizeLine.Line,
            FrameNames = values.FrameNames,
            GeneratorFile = generatorFile,
            Fingerprint = Hash(file, generatorFile),
            AllowOutside = allowOutside,
            Generators = generators,
            TextureLines = [.. new[] { (Parameters.SkyTexture, values.Scene.SkyTexture), (Parameters.DiscTexture, values.Scene.DiscTexture) }
                .Where(t => t.Item2 is not null && lines.ContainsKey(t.Item1))
                .Select(t => (t.Item1.Key, lines[t.Item1].Line, t.Item2!))],
        };
    }

    /// <summary>
    /// Whether a path a control file names lies outside the control file's folder (through a link anywhere on the
    /// way, compared as real paths), or is itself a symbolic link.
    /// </summary>
    /// <param name="folder">The control file's folder.</param>
    /// <param name="target">The full path named.</param>
    /// <param name="isFolder">True for the output folder, false for a texture file.</param>
    /// <returns>Null when it is inside and not a link, else the message (which says nothing of whether it exists).</returns>
    public static string? OutsideProblem(string folder, string target, bool isFolder)
    {
        ArgumentNullException.ThrowIfNull(folder);
        ArgumentNullException.ThrowIfNull(target);
        // Judged on real paths, every link resolved: a folder inside that is a link to one outside is outside.
        bool outside;
        try
        {
            outside = !RealPath.IsInside(folder, target);
        }
        catch (FileProblemException)
        {
            outside = true; // links that loop lead nowhere inside
        }

        FileSystemInfo info = isFolder ? new DirectoryInfo(target) : new FileInfo(target);
        return outside || (info.Exists && info.LinkTarget is not null)
            ? "must be inside the control file's folder and not a symbolic link (--allow-outside lets a trusted control file name others)"
            : null;
    }

    private static void Confine(string controlPath, string folder, string target, int line, string what, bool isFolder)
    {
        if (OutsideProblem(folder, target, isFolder) is string problem)
        {
            throw ControlFileException.At(controlPath, line, $"{what} {problem}");
        }
    }

    /// <summary>
    /// A path a control file names, as this machine reads it: '\' is a folder separator on every machine, so a line
    /// written on a Windows PC (<c>out\draft</c>, <c>Keyframes scenes\orbit.json</c>) names the same folder on a Linux
    /// worker instead of a folder literally called <c>out\draft</c>, which would split the film in two.
    /// </summary>
    /// <param name="path">The path as written.</param>
    /// <returns>The path with this machine's separators.</returns>
    public static string Portable(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        return OperatingSystem.IsWindows() ? path : path.Replace('\\', '/');
    }

    /// <summary>The message for a key no control file may set.</summary>
    /// <param name="key">The key.</param>
    /// <returns>The message.</returns>
    public static string UnknownKey(string key) =>
        Parameters.ByKey(key) is { } p && (p.Use & ParameterUse.Path) != 0
            ? $"'{key}' is set for each frame by the camera path, not by a setting (settings: {string.Join(", ", Parameters.ControlFileKeys())})"
            : Parameters.DidYouMean(key, Parameters.ControlFileKeys()) is string near
                ? $"unknown setting '{key}' (did you mean '{near}'? known: {string.Join(", ", Parameters.ControlFileKeys())})"
                : $"unknown setting '{key}' (known: {string.Join(", ", Parameters.ControlFileKeys())})";

    /// <summary>The PNG of a frame.</summary>
    /// <param name="frame">The frame.</param>
    /// <returns>Its path.</returns>
    public string FramePath(int frame) => FramePath(OutputFolder, frame, FrameNames);

    /// <summary>The scene and render settings of one frame.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="threads">Render threads (0: all cores).</param>
    /// <returns>The scene and settings.</returns>
    /// <exception cref="ControlFileException">The frame is beyond the path, or its scene is invalid.</exception>
    public (SceneDescription Scene, RenderSettings Settings) Frame(int frame, int threads = 0)
    {
        int count;
        try
        {
            count = Generator.FrameCount(Fps);
        }
        catch (Exception e) when (e is not OutOfMemoryException)
        {
            throw new ControlFileException(string.Create(CultureInfo.InvariantCulture, $"{Path}:1: the scene generator {Generator.Name} failed to count its frames at {Fps} fps: {e.GetType().Name}: {e.Message}"), e);
        }

        if (frame < 0 || frame >= count)
        {
            throw new ControlFileException(string.Create(CultureInfo.InvariantCulture, $"{Path}: frame {frame} is beyond {Generator.Name}'s path (frames 0 to {count - 1} at {Fps} fps)"));
        }

        SceneDescription scene;
        try
        {
            // A generator may be a user's assembly: whatever it throws is an error of the control file's line 1.
            scene = Generator.Frame(_base.Scene, frame, Fps)
                ?? throw new ControlFileException(string.Create(CultureInfo.InvariantCulture, $"{Path}:1: the scene generator {Generator.Name} gave no scene for frame {frame}"));
        }
        catch (Exception e) when (e is not ControlFileException and not OutOfMemoryException)
        {
            throw new ControlFileException(string.Create(CultureInfo.InvariantCulture, $"{Path}:1: the scene generator {Generator.Name} failed for frame {frame}: {e.GetType().Name}: {e.Message}"), e);
        }

        var values = new ParameterValues { Scene = scene, Render = _base.Render with { Threads = threads } };
        if (Parameters.Validate(values) is { } problem)
        {
            throw ControlFileException.At(Path, 1, string.Create(CultureInfo.InvariantCulture, $"frame {frame}: {problem.Parameter.Key}: {problem.Message}"));
        }

        return (values.Scene, values.Render);
    }

    /// <summary>Checks every frame's scene before anything is claimed.</summary>
    /// <param name="frames">The frames.</param>
    /// <exception cref="ControlFileException">A frame is beyond the path or its scene is invalid.</exception>
    public void ValidateFrames(IEnumerable<int> frames)
    {
        ArgumentNullException.ThrowIfNull(frames);
        foreach (int frame in frames)
        {
            Frame(frame);
        }
    }

    /// <summary>The file in an output folder that names the control file whose frames it holds.</summary>
    public const string OwnerMarker = ".graviray-film";

    /// <summary>
    /// Checks that the output folder can be written, creating it if needed, and that it is this film's: a folder holds
    /// the frames of one control file, named in its <see cref="OwnerMarker"/> file (relative to the folder, so every
    /// machine of a farm reads the same name), so that two films naming one folder (frames and ./frames, or names
    /// that differ only in case on a share) cannot overwrite each other's frames.
    /// </summary>
    /// <exception cref="OutputFolderException">It cannot be written, or it is another film's.</exception>
    public void CheckOutputFolder()
    {
        try
        {
            Directory.CreateDirectory(OutputFolder);
            string marker = System.IO.Path.Combine(OutputFolder, OwnerMarker);
            string mine = System.IO.Path.GetRelativePath(RealPath.Of(OutputFolder), RealPath.Of(Path)).Replace('\\', '/');
            if (File.Exists(marker))
            {
                string? named = File.ReadLines(marker).Where(l => l.StartsWith("control=", StringComparison.Ordinal)).Select(l => l["control=".Length..].Trim()).FirstOrDefault();
                if (named is not null && !string.Equals(named, mine, StringComparison.OrdinalIgnoreCase))
                {
                    throw new OutputFolderException($"{OutputFolder} holds the frames of another film, {named} (its {OwnerMarker} says so): give {Path} an output folder of its own (line 2), or delete {System.IO.Path.Combine(OutputFolder, OwnerMarker)} if that film is gone");
                }
            }
            else
            {
                AtomicFile.WriteAllText(marker, $"# The frames in this folder belong to the graviray film below (relative to this folder); another control file\n# naming this folder is refused, so two films never overwrite each other's frames.\ncontrol={mine}\n");
            }

            string probe = AtomicFile.ProbeName(OutputFolder, "graviray-write-test");
            File.WriteAllBytes(probe, []);
            File.Delete(probe);
        }
        catch (Exception e) when (e is (IOException and not OutputFolderException) or UnauthorizedAccessException)
        {
            throw new OutputFolderException($"output folder {OutputFolder} is not writable: {e.Message}", e);
        }
    }
}

/// <summary>
/// The frame callback of a render farm worker: renders a claimed frame of a <see cref="RenderJob"/> and writes its
/// PNG (temporary file, then rename) before the queue marks it finished.
/// </summary>
/// <param name="job">The job.</param>
/// <param name="threads">Render threads (0: all cores).</param>
/// <param name="textures">Loads the textures a scene needs.</param>
/// <param name="faults">A test's fault hook.</param>
public sealed class FrameRenderProcessor(RenderJob job, int threads, Func<SceneDescription, (Texture? Sky, Texture? Disc)> textures, IFaultHook faults) : IFrameProcessor
{
    /// <summary>
    /// Gets or sets the longest a frame may take, its scene and its render together, before it is given up as a failure
    /// of that frame (counted against --max-failures); infinite: no limit.
    /// </summary>
    public TimeSpan TimeLimit { get; set; } = Timeout.InfiniteTimeSpan;

    /// <summary>Gets the job frames are rendered with now (a sanctioned change of settings replaces it).</summary>
    public RenderJob Job => job;

    /// <inheritdoc />
    public string? Version => job.Fingerprint;

    /// <summary>
    /// A frame's scene from the generator, on a thread of its own: a generator is a user's code and may hang, and a
    /// worker must still obey SIGTERM within seconds and give the frame up at its time limit. A thread left hanging is
    /// abandoned (a background thread, so it does not keep the process alive).
    /// </summary>
    private (SceneDescription Scene, RenderSettings Settings) SceneOf(int frame, CancellationToken cancel)
    {
        RenderJob current = job;
        var task = Task.Factory.StartNew(() => current.Frame(frame, threads), CancellationToken.None, TaskCreationOptions.LongRunning, TaskScheduler.Default);
        try
        {
            task.Wait(cancel);
        }
        catch (AggregateException e) when (e.InnerException is not null)
        {
            System.Runtime.ExceptionServices.ExceptionDispatchInfo.Capture(e.InnerException).Throw();
        }

        return task.Result;
    }

    /// <summary>
    /// Before each claim: the settings and scene file as they stand must be the ones this worker renders with. A change
    /// that <c>control set</c> made (the file's fingerprint line names what it now holds) is taken up: the job is
    /// compiled again and every frame checked. Any other change (a hand edit, in place or by rename, of the control
    /// file or its scene file) stops the worker with what to do, so no frame is rendered with settings that no longer
    /// hold, and none with a mix.
    /// </summary>
    /// <inheritdoc />
    public string? Prepare(ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(file);
        string now = RenderJob.FingerprintOf(file, job.Path);
        if (now == job.Fingerprint)
        {
            return null;
        }

        if (RenderJob.DeclaredFingerprint(file) != now)
        {
            throw new ControlFileException($"{job.Path}: the film's settings or its scene file changed since this worker started (fingerprint {job.Fingerprint}, now {now}), but not through control set; this worker stopped rather than render with settings that no longer hold. To change a running film: graviray control set {job.Path} key=value; to accept an edit made by hand: graviray control set {job.Path} (it lists the finished frames made with other settings), then start the workers again");
        }

        RenderJob next = RenderJob.Compile(file, job.Path, job.AllowOutside, job.Generators);
        next.ValidateFrames(file.Frames.Keys);
        string before = job.Fingerprint;
        job = next;
        return $"the film's settings were changed by control set (fingerprint {before}, now {now}): rendering with them from here";
    }

    /// <inheritdoc />
    public string Process(int frame, IFrameClaim claim, CancellationToken cancel)
    {
        ArgumentNullException.ThrowIfNull(claim);
        SceneDescription scene;
        RenderSettings settings;
        using var limit = new CancellationTokenSource(TimeLimit);
        using var both = CancellationTokenSource.CreateLinkedTokenSource(cancel, limit.Token);
        try
        {
            (scene, settings) = SceneOf(frame, both.Token);
        }
        catch (ControlFileException e)
        {
            // Every frame's scene was valid when the worker started, so a generator that fails now (an I/O error of
            // its own, a scene that turns invalid only now) fails this frame, not the farm: the worker counts it
            // against --max-failures and goes on.
            throw new FrameRenderException(e.Message, e);
        }
        catch (OperationCanceledException) when (!cancel.IsCancellationRequested)
        {
            throw new FrameRenderException(string.Create(CultureInfo.InvariantCulture, $"the scene generator {job.Generator.Name} gave no scene for frame {frame} within the frame time limit ({TimeLimit.TotalSeconds:F0} s); its thread was abandoned"));
        }

        string path = job.FramePath(frame);

        // Checked before the render, so no time is spent on a frame that cannot be written, and again by the write.
        if (FileKinds.OutputProblem(path) is string problem)
        {
            throw new FrameFailedException($"{path} {problem}");
        }

        (Texture? sky, Texture? disc) = textures(scene);
        Frame image;
        try
        {
            image = new FrameRenderer(scene, settings, sky, disc).Render(both.Token);
        }
        catch (OperationCanceledException) when (!cancel.IsCancellationRequested)
        {
            throw new FrameRenderException(string.Create(CultureInfo.InvariantCulture, $"frame {frame} took longer than the frame time limit ({TimeLimit.TotalSeconds:F0} s; render --frame-time-limit sets it)"));
        }

        faults.Reached("rendered");
        try
        {
            // Renamed into place only while this worker still holds the frame.
            FrameImage.SavePng(image, path, faults, FrameRecord.Of(scene, settings, frame, job.Path), claim.CommitWhileHeld);
        }
        catch (CommitRefusedException e)
        {
            throw new FrameClaimLostException(e.Message, e);
        }
        catch (FileProblemException e)
        {
            throw new FrameFailedException(e.Message, e);
        }

        // What was renamed into place must be a whole PNG of the film's size before the frame is marked finished.
        if (PngCheck.Problem(path, settings.Width, settings.Height) is string written)
        {
            throw new FrameFailedException($"{path} {written} just after it was written");
        }

        faults.Reached("png-written");
        RenderReport r = image.Report;
        return string.Create(CultureInfo.InvariantCulture,
            $"done in {r.Elapsed.TotalSeconds:F2} s, {r.Rays} rays ({r.Rays / Math.Max(r.Elapsed.TotalSeconds, 1e-9):F0} rays/s), {r.Undetermined} undetermined -> {path}");
    }
}

/// <summary>
/// A frame's scene could not be made when it was rendered (its generator threw, or gave an invalid scene): the
/// frame's failure, counted against <c>--max-failures</c>, never a reason to stop the farm.
/// </summary>
public sealed class FrameRenderException : Exception
{
    /// <summary>Creates the exception.</summary>
    public FrameRenderException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public FrameRenderException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public FrameRenderException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}

/// <summary>The control file's output folder cannot be written; nothing was claimed.</summary>
public sealed class OutputFolderException : IOException
{
    /// <summary>Creates the exception.</summary>
    public OutputFolderException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public OutputFolderException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public OutputFolderException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}
