using System;
using System.Linq;
using System.CommandLine;
using System.Globalization;
using System.IO;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray still</c>: renders one frame of a scene to PNG. With no options it renders the default scene
/// (spin 0.9, camera at r = 30, inclination 80, disc ISCO..20, sky and disc). Every scene and render parameter of
/// the table (<see cref="Rendering.Parameters"/>) is an option; <c>--scene NAME --frame N --fps F</c> takes the camera from a
/// scene generator's path instead.
/// </summary>
public sealed class StillCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public StillCommand(Terminal? terminal = null)
        : base("still", "Render one frame of a scene to PNG (with no options: the default scene).")
    {
        _terminal = terminal ?? Terminal.Redirected;
        Options.Add(OutputOption);
        foreach (Option option in SceneOptions.All)
        {
            Options.Add(option);
        }

        Options.Add(SceneOption);
        Options.Add(FrameOption);
        Options.Add(FpsOption);
        Options.Add(ControlOption);
        Options.Add(FromPngOption);
        Options.Add(AllowOutsideOption);
        SetAction(Execute);
    }

    /// <summary>Gets the scene and render parameters' options.</summary>
    public ParameterOptions SceneOptions { get; } = new(ParameterUse.Still);

    /// <summary>Gets --output.</summary>
    public Option<FileInfo> OutputOption { get; } = new("--output", "-o") { Description = "PNG file to write: written to a temporary file, then renamed into place; only a regular file is replaced (never a folder, link, FIFO or device). '-' writes the PNG to standard output (the report goes to standard error).", DefaultValueFactory = _ => new FileInfo("still.png"), HelpName = "FILE.png" };

    /// <summary>Gets --scene.</summary>
    public Option<string?> SceneOption { get; } = new("--scene") { Description = "Take the camera from a scene generator's path (for example DefaultPath); needs --frame and --fps." };

    /// <summary>Gets --frame.</summary>
    public Option<int?> FrameOption { get; } = new("--frame") { Description = "Frame number on the --scene path." };

    /// <summary>Gets --control.</summary>
    public Option<FileInfo?> ControlOption { get; } = new("--control") { Description = "Render frame --frame of this control file with all its settings, bit-identical to the PNG a worker writes for it (scene options may not be given with it; --threads may).", HelpName = "CONTROL_FILE" };

    /// <summary>Gets --from-png.</summary>
    public Option<FileInfo?> FromPngOption { get; } = new("--from-png") { Description = "Render again the frame a graviray PNG records in its text chunks (every scene and render setting; relative textures from beside its control file, else the working folder). Scene options may not be given with it; --threads may.", HelpName = "FRAME.png" };

    /// <summary>Gets --allow-outside.</summary>
    public Option<bool> AllowOutsideOption { get; } = new("--allow-outside") { Description = "With --control: trust it to name textures outside its own folder." };

    /// <summary>Gets --fps.</summary>
    public Option<double> FpsOption { get; } = new("--fps") { Description = "Frames per second of the --scene path.", DefaultValueFactory = _ => 25.0 };

    /// <summary>Builds the scene and render settings the options describe, validated as a whole.</summary>
    /// <param name="parse">The parse result.</param>
    /// <returns>The values.</returns>
    /// <exception cref="UsageException">An option is wrong: names the flag as typed.</exception>
    public ParameterValues ValuesFrom(ParseResult parse)
    {
        ArgumentNullException.ThrowIfNull(parse);
        ParameterValues values = SceneOptions.Read(parse);
        values.Scene = values.Scene with
        {
            SkyTexture = values.Scene.SkyTexture is string sky ? Path.GetFullPath(sky) : null,
            DiscTexture = values.Scene.DiscTexture is string disc ? Path.GetFullPath(disc) : null,
        };

        string? sceneName = parse.GetValue(SceneOption);
        int? frame = parse.GetValue(FrameOption);
        if (sceneName is null)
        {
            if (frame is not null)
            {
                throw new UsageException("--frame: needs --scene");
            }

            SceneOptions.Validate(parse, values);
            return values;
        }

        ISceneGenerator generator = SceneGenerators.BuiltIn.Find(sceneName)
            ?? throw new UsageException($"--scene: unknown scene generator '{sceneName}' (known: {string.Join(", ", SceneGenerators.BuiltIn.All.Select(g => g.Name))})");
        double fps = parse.GetValue(FpsOption);
        if (!(fps > 0) || !double.IsFinite(fps))
        {
            throw new UsageException("--fps: must be a number > 0");
        }

        if (frame is not int n || n < 0 || n >= generator.FrameCount(fps))
        {
            throw new UsageException($"--frame: {generator.Name} at {fps.ToString(CultureInfo.InvariantCulture)} fps has frames 0 to {generator.FrameCount(fps) - 1}");
        }

        values.Scene = generator.Frame(values.Scene, n, fps);
        SceneOptions.Validate(parse, values);
        return values;
    }

    /// <summary>The scene and settings a graviray PNG records, and the record to write again.</summary>
    private (SceneDescription Scene, RenderSettings Settings, FrameRecord Record) FromPng(ParseResult parse, FileInfo png)
    {
        string[] given = SceneOptions.All.Append(SceneOption).Append(FpsOption).Append(FrameOption)
            .Where(o => o.Name != Rendering.Parameters.Threads.Flag && parse.GetResult(o) is { Implicit: false })
            .Select(o => o.Name)
            .ToArray();
        if (given.Length > 0)
        {
            throw new UsageException($"--from-png: the PNG gives the scene; do not give {string.Join(", ", given)} with it");
        }

        if (IO.FileKinds.InputProblem(png.FullName) is string missing)
        {
            throw new UsageException($"--from-png: {png.FullName} {missing}");
        }

        FrameRecord? record;
        try
        {
            record = FrameRecord.Read(png.FullName);
        }
        catch (Exception e) when (e is SixLabors.ImageSharp.ImageFormatException or IOException)
        {
            throw new UsageException($"--from-png: {png.FullName} is not a PNG ({e.Message})", e);
        }

        if (record is null)
        {
            throw new UsageException($"--from-png: {png.FullName} records no settings (it was not written by graviray, or by a version before frames carried them)");
        }

        // Relative textures start from the control file's folder: the nearest folder above the PNG that holds a file
        // of the control file's name (frames/ sits beside it), else the working folder.
        string textureBase = Directory.GetCurrentDirectory();
        if (record[FrameRecord.ControlKeyword] is string name)
        {
            for (DirectoryInfo? d = png.Directory; d is not null; d = d.Parent)
            {
                if (File.Exists(Path.Combine(d.FullName, name)))
                {
                    textureBase = d.FullName;
                    break;
                }
            }
        }

        (ParameterValues? values, string? problem) = record.ToValues(textureBase);
        if (values is null)
        {
            throw new UsageException($"--from-png: {png.FullName}: {problem}");
        }

        int threads = SceneOptions.Read(parse).Render.Threads;
        if (RenderSettings.CheckThreads(threads) is string threadProblem)
        {
            throw new UsageException("--threads: " + threadProblem);
        }

        RenderSettings settings = values.Render with { Threads = threads };
        int? frame = int.TryParse(record[FrameRecord.FrameKeyword], NumberStyles.None, CultureInfo.InvariantCulture, out int n) ? n : null;
        string? control = record[FrameRecord.ControlKeyword] is string c ? Path.Combine(textureBase, c) : null;
        return (values.Scene, settings, FrameRecord.Of(values.Scene, settings, frame, control));
    }

    /// <summary>The scene and settings of one frame of a control file, exactly as a worker renders it.</summary>
    private (SceneDescription Scene, RenderSettings Settings, Jobs.FilmFiles Film) FromControl(ParseResult parse, FileInfo control)
    {
        string[] given = SceneOptions.All.Append(SceneOption).Append(FpsOption)
            .Where(o => o.Name != Rendering.Parameters.Threads.Flag && parse.GetResult(o) is { Implicit: false })
            .Select(o => o.Name)
            .ToArray();
        if (given.Length > 0)
        {
            throw new UsageException($"--control: the control file gives the scene; do not give {string.Join(", ", given)} with it");
        }

        if (parse.GetValue(FrameOption) is not int frame)
        {
            throw new UsageException("--frame: needed with --control");
        }

        int threads = SceneOptions.Read(parse).Render.Threads;
        if (RenderSettings.CheckThreads(threads) is string problem)
        {
            throw new UsageException("--threads: " + problem);
        }

        try
        {
            var store = new Queue.ControlStore(control.FullName);
            Queue.ControlFile file = store.Read();
            Jobs.RenderJob job = Jobs.RenderJob.Compile(file, store.Path, parse.GetValue(AllowOutsideOption));
            job.CheckInputs();
            (SceneDescription scene, RenderSettings settings) = job.Frame(frame, threads);
            return (scene, settings, Jobs.FilmFiles.Of(job, file));
        }
        catch (Queue.ControlFileException e)
        {
            throw new UsageException("--control: " + e.Message, e);
        }
    }

    private int Execute(ParseResult parse)
    {
        TextWriter output = parse.InvocationConfiguration.Output;
        SceneDescription scene;
        RenderSettings settings;
        Jobs.FilmFiles? film = null;
        FrameRecord record;
        if (parse.GetValue(ControlOption) is FileInfo control)
        {
            if (parse.GetValue(FromPngOption) is not null)
            {
                throw new UsageException("--from-png: give it or --control, not both");
            }

            (scene, settings, film) = FromControl(parse, control);
            record = FrameRecord.Of(scene, settings, parse.GetValue(FrameOption), control.FullName);
        }
        else if (parse.GetValue(FromPngOption) is FileInfo png)
        {
            (scene, settings, record) = FromPng(parse, png);
            film = Jobs.FilmFiles.OfInputs((png.FullName, "the PNG it re-renders"));
        }
        else
        {
            ParameterValues values = ValuesFrom(parse);
            (scene, settings) = (values.Scene, values.Render);
            record = FrameRecord.Of(scene, settings, parse.GetValue(SceneOption) is null ? null : parse.GetValue(FrameOption));
        }

        FileInfo target = parse.GetValue(OutputOption)!;
        bool toStandardOutput = OutputFiles.IsStandardOutput(target);
        if (!toStandardOutput)
        {
            OutputFiles.Check("--output", target, film);
        }

        if (settings.MemoryProblem(GC.GetGCMemoryInfo().TotalAvailableMemoryBytes) is string memory)
        {
            throw new UsageException("--width/--height: " + memory);
        }

        (Texture? sky, Texture? disc) = LoadTextures(scene);
        var renderer = new FrameRenderer(scene, settings, sky, disc);
        // The bar or lines go to standard error when the PNG goes to standard output.
        Frame frame = LongTask.Run(_terminal, toStandardOutput ? parse.InvocationConfiguration.Error : output, string.Create(CultureInfo.InvariantCulture, $"{settings.Width}x{settings.Height} {settings.Quality}"), progress => renderer.Render(progress, System.Threading.CancellationToken.None));
        string written;
        if (toStandardOutput)
        {
            // The PNG is standard output, so the report goes to standard error.
            output.Flush();
            FrameImage.WritePng(frame, GravirayCli.BinaryOutput(output), record);
            output = parse.InvocationConfiguration.Error;
            written = "standard output";
        }
        else
        {
            FrameImage.SavePng(frame, target.FullName, record: record);
            written = target.FullName;
        }

        RenderReport report = frame.Report;
        output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{written}: {settings.Width}x{settings.Height} {settings.Quality}, {EffectNames.Format(scene.Effects)}; {report.Rays} rays ({report.RaysPerPixel:F2} per pixel), {report.Undetermined} undetermined, {report.Elapsed.TotalSeconds:F2} s ({report.Rays / report.Elapsed.TotalSeconds:F0} rays/s)"));
        foreach (BadPixel bad in report.BadPixels)
        {
            output.WriteLine($"undetermined pixel ({bad.X}, {bad.Y}), drawn magenta; re-trace it with: {TraceCommand.CommandLine(bad.Request)}");
        }

        return GravirayCli.ExitOk;
    }

    private static (Texture? Sky, Texture? Disc) LoadTextures(SceneDescription scene)
    {
        return Textures.For(scene);
    }
}

/// <summary>Where the shipped textures are: next to the executable (copied at build), else in textures/ of the working tree.</summary>
internal static class DefaultTextures
{
    public static string Sky => ShippedFiles.Find("textures", "sky.png");

    public static string Disc => ShippedFiles.Find("textures", "disc.png");
}

/// <summary>Files shipped with the repository: beside the executable, else in the working tree from the current folder up.</summary>
internal static class ShippedFiles
{
    /// <summary>The file <paramref name="folder"/>/<paramref name="name"/>; where it is nowhere, the path beside the executable.</summary>
    public static string Find(string folder, string name)
    {
        string beside = Path.Combine(AppContext.BaseDirectory, folder, name);
        if (File.Exists(beside))
        {
            return beside;
        }

        for (DirectoryInfo? d = new(Directory.GetCurrentDirectory()); d is not null; d = d.Parent)
        {
            string candidate = Path.Combine(d.FullName, folder, name);
            if (File.Exists(candidate))
            {
                return candidate;
            }
        }

        return beside;
    }
}
