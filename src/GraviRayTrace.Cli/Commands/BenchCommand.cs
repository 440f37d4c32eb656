using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Cli.Reports;
using GraviRayTrace.Rendering;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray bench accuracy</c>: what accuracy costs, as tables, a CSV and charts.</summary>
public sealed class BenchCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public BenchCommand(Terminal? terminal = null)
        : base("bench", "Measure what accuracy costs.")
    {
        _terminal = terminal ?? Terminal.Redirected;
        var accuracy = new Command("accuracy", "Sweep the tolerance (1e-3 to 1e-12) over fixed rays and the quality modes over a default-scene frame; time, steps and error against a far tighter reference computed in the same run; each effect's cost.");
        accuracy.Options.Add(OutputOption);
        accuracy.Options.Add(QuickOption);
        accuracy.Options.Add(RunsOption);
        accuracy.SetAction(Execute);
        Subcommands.Add(accuracy);

        var film = new Command("film", "Render a fixed sample of frames spread along a film (default: the 2015 path at 1600 x 1200 High) and project the whole film's time on this machine.");
        film.Options.Add(FilmControlOption);
        film.Options.Add(FilmFramesOption);
        film.Options.Add(FilmToleranceOption);
        film.Options.Add(FilmThreadsOption);
        film.Options.Add(FilmOutputOption);
        film.Options.Add(FilmPacketsOption);
        film.Options.Add(FilmAsWorkerOption);
        film.SetAction(ExecuteFilm);
        Subcommands.Add(film);
    }

    /// <summary>Gets bench film's --control.</summary>
    public Option<FileInfo?> FilmControlOption { get; } = new("--control") { Description = "The film to sample (default: the 2015 camera path, DefaultPath, at 1600 x 1200 High, 25 fps, with the default scene).", HelpName = "CONTROL_FILE" };

    /// <summary>Gets bench film's --frames.</summary>
    public Option<int> FilmFramesOption { get; } = new("--count") { Description = "How many frames to render, spread evenly from the film's first frame to its last.", DefaultValueFactory = _ => 12, HelpName = "N" };

    /// <summary>Gets bench film's --tolerance.</summary>
    public Option<double?> FilmToleranceOption { get; } = new("--tolerance") { Description = "Trace every frame at this tolerance instead of the film's (to compare).", HelpName = "NUMBER" };

    /// <summary>Gets bench film's --threads.</summary>
    public Option<int> FilmThreadsOption { get; } = new("--threads") { Description = "Threads; 0 means all cores.", DefaultValueFactory = _ => 0 };

    /// <summary>Gets bench film's --packets.</summary>
    public Option<string> FilmPacketsOption { get; } = PacketChoice.Create();

    /// <summary>Gets bench film's --as-worker.</summary>
    public Option<bool> FilmAsWorkerOption { get; } = new("--as-worker") { Description = "Render the frames as a farm does instead: one graviray render process on a control file of their own (beside --control's, removed afterwards), timed from its start to its exit, PNGs and control-file updates included." };

    /// <summary>Gets bench film's --output.</summary>
    public Option<FileInfo?> FilmOutputOption { get; } = new("--output", "-o") { Description = "Also write the report (Markdown) to this file.", HelpName = "FILE.md" };

    /// <summary>Gets --output.</summary>
    public Option<DirectoryInfo> OutputOption { get; } = new("--output", "-o") { Description = "Folder for accuracy.md, accuracy.csv and the charts (created if missing).", DefaultValueFactory = _ => new DirectoryInfo("bench"), HelpName = "FOLDER" };

    /// <summary>Gets --quick.</summary>
    public Option<bool> QuickOption { get; } = new("--quick") { Description = "Fewer tolerances and smaller frames: under a minute on 2 cores." };

    /// <summary>Gets --runs.</summary>
    public Option<int> RunsOption { get; } = new("--runs") { Description = "Timed runs per setting (the median is reported).", DefaultValueFactory = _ => 3 };

    private int ExecuteFilm(ParseResult parse)
    {
        TextWriter output = parse.InvocationConfiguration.Output;
        int count = parse.GetValue(FilmFramesOption), threads = parse.GetValue(FilmThreadsOption);
        PreviewCommand.Check("--count", count, 1, 1000);
        if (RenderSettings.CheckThreads(threads) is string threadProblem)
        {
            throw new UsageException("--threads: " + threadProblem);
        }

        double? tolerance = parse.GetValue(FilmToleranceOption);
        if (tolerance is double t && Tracing.TraceSettings.CheckTolerance(t) is string toleranceProblem)
        {
            throw new UsageException("--tolerance: " + toleranceProblem);
        }

        Jobs.RenderJob job;
        Jobs.FilmFiles? films = null;
        Queue.ControlFile? controlFile = null;
        if (parse.GetValue(FilmControlOption) is FileInfo control)
        {
            var store = new Queue.ControlStore(control.FullName);
            Queue.ControlFile file = store.Read();
            job = Jobs.RenderJob.Compile(file, store.Path);
            films = Jobs.FilmFiles.Of(job, file);
            controlFile = file;
        }
        else
        {
            job = Jobs.RenderJob.Compile(Queue.ControlFile.Parse("DefaultPath\nfilm-bench\n1600 1200\n25\nHigh\n", "film-bench.control"), Path.GetFullPath("film-bench.control"));
        }

        FileInfo? report = parse.GetValue(FilmOutputOption);
        if (report is not null)
        {
            OutputFiles.Check("--output", report, films);
        }

        int filmFrames = Math.Min(job.Generator.FrameCount(job.Fps), Queue.FrameList.MaxFrames);
        int[] frames = FilmBench.Sample(filmFrames, count);
        output.WriteLine($"machine: {FilmBench.Machine()}");
        if (parse.GetValue(FilmAsWorkerOption))
        {
            if (tolerance is not null || parse.GetValue(FilmPacketsOption) != "auto")
            {
                throw new UsageException("--as-worker: a worker renders the film's own settings in this machine's registers; leave out --tolerance and --packets");
            }

            WorkerRun run = WorkerBench.Run(job, controlFile, frames, threads);
            string workerReport = WorkerBench.ToMarkdown(run, filmFrames);
            output.Write(workerReport);
            if (report is not null)
            {
                AtomicFile.WriteAllText(report.FullName, workerReport);
            }

            return run.ExitCode == GravirayCli.ExitOk && run.Frames.Count == frames.Length
                ? GravirayCli.ExitOk
                : throw new IOException($"the worker process ended with exit code {run.ExitCode} after {run.Frames.Count} of {frames.Length} frames");
        }

        IReadOnlyList<FilmBenchRow> rows;
        PacketWidth? packets = PacketChoice.Parse(parse.GetValue(FilmPacketsOption)!);
        string packetsUsed = PacketChoice.Describe(packets);
        output.WriteLine($"packets: {packetsUsed}");
        rows = LongTask.Run(_terminal, parse.InvocationConfiguration.Error, "bench film", progress => FilmBench.Run(job, frames, threads, tolerance, packets, Textures.For, row =>
            {
                string line = string.Create(CultureInfo.InvariantCulture, $"frame {row.Frame} (r = {row.Distance:0.#}): {row.Seconds:F2} s, {row.Rays} rays");
                if (_terminal.Interactive)
                {
                    Spectre.Console.AnsiConsole.WriteLine(line);
                }
                else
                {
                    output.WriteLine(line);
                }

                progress((double)Array.IndexOf(frames, row.Frame) / frames.Length + (1.0 / frames.Length));
            }));

        string markdown = FilmBench.ToMarkdown(job, rows, threads, tolerance, packetsUsed);
        output.WriteLine();
        output.Write(markdown);
        if (report is not null)
        {
            AtomicFile.WriteAllText(report.FullName, markdown);
        }

        return GravirayCli.ExitOk;
    }

    private int Execute(ParseResult parse)
    {
        Charts.EnsureAvailable();
        TextWriter output = parse.InvocationConfiguration.Output;
        int runs = parse.GetValue(RunsOption);
        if (runs < 1 || runs > 50)
        {
            throw new UsageException("--runs: must be from 1 to 50");
        }

        DirectoryInfo folder = parse.GetValue(OutputOption)!;
        try
        {
            Directory.CreateDirectory(folder.FullName);
        }
        catch (IOException e)
        {
            throw new UsageException($"--output: cannot create {folder.FullName}: {e.Message}", e);
        }

        Texture sky, disc;
        sky = Texture.Load(DefaultTextures.Sky);
        disc = Texture.Load(DefaultTextures.Disc);

        // Each step's line is printed as it is done (above the bar on a terminal); the bar shows the steps and an ETA.
        AccuracyReport report = LongTask.Run(_terminal, parse.InvocationConfiguration.Error, "bench accuracy", fraction => AccuracyBench.Run(
            new AccuracyBenchOptions(parse.GetValue(QuickOption), runs),
            sky,
            disc,
            line =>
            {
                if (_terminal.Interactive)
                {
                    Spectre.Console.AnsiConsole.WriteLine(line);
                }
                else
                {
                    output.WriteLine(line);
                    output.Flush();
                }
            },
            _terminal.Interactive ? fraction : null));
        string markdown = AccuracyReportWriter.ToMarkdown(report);
        AtomicFile.WriteAllText(Path.Combine(folder.FullName, "accuracy.md"), markdown);
        AtomicFile.WriteAllText(Path.Combine(folder.FullName, "accuracy.csv"), AccuracyReportWriter.ToCsv(report));
        Charts.RayErrorAgainstTime(report, Path.Combine(folder.FullName, "rays-error-vs-time.png"));
        Charts.FrameErrorAgainstTime(report, Path.Combine(folder.FullName, "frames-error-vs-time.png"));
        Charts.TimePerQuality(report, Path.Combine(folder.FullName, "time-per-quality.png"));
        output.WriteLine();
        output.Write(markdown);
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"\nwrote accuracy.md, accuracy.csv, rays-error-vs-time.png, frames-error-vs-time.png, time-per-quality.png to {folder.FullName}"));
        return GravirayCli.ExitOk;
    }
}
