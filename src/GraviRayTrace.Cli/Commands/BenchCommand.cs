using System.CommandLine;
using System.Globalization;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Cli.Reports;
using GraviRayTrace.Rendering;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray bench accuracy</c>: what accuracy costs, as tables, a CSV and charts.</summary>
public sealed class BenchCommand : Command
{
    /// <summary>Creates the command.</summary>
    public BenchCommand()
        : base("bench", "Measure what accuracy costs.")
    {
        var accuracy = new Command("accuracy", "Sweep the tolerance (1e-3 to 1e-12) over fixed rays and the quality modes over a default-scene frame; time, steps and error against a far tighter reference computed in the same run; each effect's cost.");
        accuracy.Options.Add(OutputOption);
        accuracy.Options.Add(QuickOption);
        accuracy.Options.Add(RunsOption);
        accuracy.SetAction(Execute);
        Subcommands.Add(accuracy);
    }

    /// <summary>Gets --output.</summary>
    public Option<DirectoryInfo> OutputOption { get; } = new("--output") { Description = "Folder for accuracy.md, accuracy.csv and the charts (created if missing).", DefaultValueFactory = _ => new DirectoryInfo("bench"), HelpName = "FOLDER" };

    /// <summary>Gets --quick.</summary>
    public Option<bool> QuickOption { get; } = new("--quick") { Description = "Fewer tolerances and smaller frames: under a minute on 2 cores." };

    /// <summary>Gets --runs.</summary>
    public Option<int> RunsOption { get; } = new("--runs") { Description = "Timed runs per setting (the median is reported).", DefaultValueFactory = _ => 3 };

    private int Execute(ParseResult parse)
    {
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
        try
        {
            sky = Texture.Load(DefaultTextures.Sky);
            disc = Texture.Load(DefaultTextures.Disc);
        }
        catch (TextureException e)
        {
            throw new UsageException(e.Message, e);
        }

        // Each step's line is printed as it is done (above the bar on a terminal); the bar shows the steps and an ETA.
        AccuracyReport report = LongTask.Run(parse.InvocationConfiguration.Error, "bench accuracy", fraction => AccuracyBench.Run(
            new AccuracyBenchOptions(parse.GetValue(QuickOption), runs),
            sky,
            disc,
            line =>
            {
                if (GravirayCli.Interactive)
                {
                    Spectre.Console.AnsiConsole.WriteLine(line);
                }
                else
                {
                    output.WriteLine(line);
                    output.Flush();
                }
            },
            GravirayCli.Interactive ? fraction : null));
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
