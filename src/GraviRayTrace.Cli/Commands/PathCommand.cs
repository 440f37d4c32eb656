using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using System.Linq;
using GraviRayTrace.Cli.Reports;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray path CONTROL_FILE|SCENE.json</c>: the flight before the hours it costs. A chart of the camera path
/// (distance, inclination, azimuth and field of view against time, and a top and a side view of the track around
/// the hole) and a contact sheet of Low-quality frames spread along it.
/// </summary>
public sealed class PathCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public PathCommand(Terminal? terminal = null)
        : base("path", "Chart a camera path and render a contact sheet of Low-quality frames along it, before rendering the film.")
    {
        _terminal = terminal ?? Terminal.Redirected;
        Arguments.Add(InputArgument);
        Options.Add(ChartOption);
        Options.Add(SheetOption);
        Options.Add(ThumbsOption);
        Options.Add(ColumnsOption);
        Options.Add(ThumbWidthOption);
        Options.Add(FpsOption);
        Options.Add(NoSheetOption);
        Options.Add(AllowOutsideOption);
        SetAction(Execute);
    }

    /// <summary>Gets the input argument.</summary>
    public Argument<FileInfo> InputArgument { get; } = new("CONTROL_FILE|SCENE.json") { Description = "A control file (its camera path, settings and frames) or a scene file (its keyframes over the default scene)." };

    /// <summary>Gets --chart.</summary>
    public Option<FileInfo?> ChartOption { get; } = new("--output", "-o", "--chart") { Description = "The chart to write (default: the input's name with -path.png).", HelpName = "FILE.png" };

    /// <summary>Gets --sheet.</summary>
    public Option<FileInfo?> SheetOption { get; } = new("--sheet") { Description = "The contact sheet to write (default: the input's name with -path-sheet.png).", HelpName = "FILE.png" };

    /// <summary>Gets --thumbs.</summary>
    public Option<int> ThumbsOption { get; } = new("--thumbs") { Description = "Frames on the contact sheet, spread evenly from the first to the last.", DefaultValueFactory = _ => 12 };

    /// <summary>Gets --columns.</summary>
    public Option<int> ColumnsOption { get; } = new("--columns") { Description = "Thumbnails a row.", DefaultValueFactory = _ => 4 };

    /// <summary>Gets --thumb-width.</summary>
    public Option<int> ThumbWidthOption { get; } = new("--thumb-width") { Description = "A thumbnail's width in pixels (height in the film's proportions).", DefaultValueFactory = _ => 240 };

    /// <summary>Gets --fps.</summary>
    public Option<double> FpsOption { get; } = new("--fps") { Description = "Frames per second for a scene file (a control file gives its own).", DefaultValueFactory = _ => 25.0 };

    /// <summary>Gets --no-sheet.</summary>
    public Option<bool> NoSheetOption { get; } = new("--no-sheet") { Description = "Draw the chart only (no frames rendered)." };

    /// <summary>Gets --allow-outside.</summary>
    public Option<bool> AllowOutsideOption { get; } = new("--allow-outside") { Description = "Trust the control file to name files outside its own folder." };

    private int Execute(ParseResult parse)
    {
        Charts.EnsureAvailable();
        FileInfo input = parse.GetValue(InputArgument)!;
        int thumbs = parse.GetValue(ThumbsOption), columns = parse.GetValue(ColumnsOption), thumbWidth = parse.GetValue(ThumbWidthOption);
        double fps = parse.GetValue(FpsOption);
        PreviewCommand.Check("--thumbs", thumbs, 1, 400);
        PreviewCommand.Check("--columns", columns, 1, 40);
        PreviewCommand.Check("--thumb-width", thumbWidth, 16, 1920);
        if (!(fps > 0 && fps <= 1000))
        {
            throw new UsageException("--fps: must be a number of frames per second above 0 and at most 1000");
        }

        string stem = Path.ChangeExtension(input.FullName, null);
        FileInfo chart = parse.GetValue(ChartOption) ?? new FileInfo(stem + "-path.png");
        FileInfo sheet = parse.GetValue(SheetOption) ?? new FileInfo(stem + "-path-sheet.png");
        (Func<int, (SceneDescription Scene, RenderSettings Render)> frameOf, int first, int last, double rate, string title, FilmFiles files) = Open(input, fps, parse.GetValue(AllowOutsideOption));
        OutputFiles.Check("--output", chart, files);
        OutputFiles.Check("--sheet", sheet, files);
        int points = Math.Min(last - first + 1, 2000);
        var samples = new List<PathSample>(points);
        for (int i = 0; i < points; i++)
        {
            int frame = points == 1 ? first : first + (int)Math.Round((last - first) * (double)i / (points - 1));
            samples.Add(new PathSample(frame, frame / rate, frameOf(frame).Scene));
        }

        TextWriter output = parse.InvocationConfiguration.Output;
        Charts.CameraPath(samples, title, chart.FullName);
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{chart.FullName}: the path of frames {first} to {last} ({(last - first) / rate:F1} s at {rate} fps)"));
        if (parse.GetValue(NoSheetOption))
        {
            return GravirayCli.ExitOk;
        }

        int count = Math.Min(thumbs, last - first + 1);
        var images = new List<Image<Rgb24>>();
        var shown = new List<int>();
        try
        {
            LongTask.Run(_terminal, output, string.Create(CultureInfo.InvariantCulture, $"{count} Low frames"), progress =>
            {
                for (int i = 0; i < count; i++)
                {
                    int frame = count == 1 ? first : first + (int)Math.Round((last - first) * (double)i / (count - 1));
                    (SceneDescription scene, RenderSettings render) = frameOf(frame);
                    int height = Math.Max(1, (int)Math.Round(thumbWidth * (double)render.Height / render.Width));
                    (Texture? sky, Texture? disc) = Textures.For(scene);
                    Frame image = new FrameRenderer(scene, new RenderSettings(thumbWidth, height, QualityMode.Low) { MaxSteps = render.MaxSteps }, sky, disc).Render();
                    images.Add(FrameImage.ToImage(image));
                    shown.Add(frame);
                    progress((i + 1.0) / count);
                    if (!_terminal.Interactive)
                    {
                        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"frame {frame} ({i + 1} of {count}): r = {scene.ViewDistance:0.##}, {image.Report.Elapsed.TotalSeconds:F1} s"));
                    }
                }

                return shown.Count;
            });

            using Image<Rgb24> contact = PreviewCommand.Sheet(images, columns);
            AtomicFile.Write(sheet.FullName, s => contact.SaveAsPng(s));
        }
        finally
        {
            foreach (Image<Rgb24> image in images)
            {
                image.Dispose();
            }
        }

        output.WriteLine($"{sheet.FullName}: Low-quality frames {string.Join(", ", shown)}");
        return GravirayCli.ExitOk;
    }

    private static (Func<int, (SceneDescription, RenderSettings)> FrameOf, int First, int Last, double Fps, string Title, FilmFiles Files) Open(FileInfo input, double fps, bool allowOutside)
    {
        if (input.Extension.Equals(".json", StringComparison.OrdinalIgnoreCase))
        {
            var generator = new KeyframeSceneGenerator(SceneFile.Load(input.FullName));
            var render = new RenderSettings(RenderSettings.DefaultWidth, RenderSettings.DefaultHeight, QualityMode.Low);
            var baseScene = new SceneDescription();
            int count = generator.FrameCount(fps);
            (SceneDescription, RenderSettings) FrameOf(int frame)
            {
                SceneDescription scene = generator.Frame(baseScene, frame, fps);
                return Parameters.Validate(scene) is { } problem
                    ? throw new UsageException(string.Create(CultureInfo.InvariantCulture, $"{input.FullName}: frame {frame}: {problem.Parameter.Key}: {problem.Message}"))
                    : (scene, render);
            }

            return (FrameOf, 0, count - 1, fps, $"{input.Name}: {generator.File.Description ?? "keyframes"}", FilmFiles.OfInputs((input.FullName, "the scene file charted")));
        }

        var store = new ControlStore(input.FullName);
        ControlFile file = store.Read();
        RenderJob job = RenderJob.Compile(file, store.Path, allowOutside);
        job.CheckInputs();
        if (file.Frames.Count == 0)
        {
            throw new UsageException($"{store.Path}: lists no frames");
        }

        job.ValidateFrames([file.Frames.Keys.Min(), file.Frames.Keys.Max()]);
        return (frame => job.Frame(frame), file.Frames.Keys.Min(), file.Frames.Keys.Max(), job.Fps, $"{input.Name}: {job.Generator.Name}", FilmFiles.Of(job, file));
    }
}
