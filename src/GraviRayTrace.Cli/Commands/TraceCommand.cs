using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray trace</c>: one ray fully specified by options, a JSON-lines batch (<c>--input</c>), or the
/// built-in sample batch (<c>--sample</c>). The options are properties so tests can parse without running.
/// </summary>
public sealed class TraceCommand : Command
{
    /// <summary>Creates the command.</summary>
    public TraceCommand()
        : base("trace", "Trace photons backward from an observer to the horizon, the disc or infinity; prints JSON.")
    {
        Options.Add(SpinOption);
        Options.Add(DistanceOption);
        Options.Add(InclinationOption);
        Options.Add(AlphaOption);
        Options.Add(BetaOption);
        Options.Add(DiscInnerOption);
        Options.Add(DiscOuterOption);
        Options.Add(ToleranceOption);
        Options.Add(MaxStepsOption);
        Options.Add(InputOption);
        Options.Add(SampleOption);
        Options.Add(PathOption);
        Options.Add(ThreadsOption);
        Options.Add(PacketsOption);
        Options.Add(OutputOption);
        SetAction(Execute);
    }

    // The scene's numbers come from the parameter table (flag, aliases, unit, range, help), with trace's own defaults;
    // the ray's own (alpha, beta) are trace's alone.

    /// <summary>Gets --spin.</summary>
    public Option<double> SpinOption { get; } = ParameterOptions.Number(Parameters.Spin, SceneDescription.DefaultSpin);

    /// <summary>Gets --distance.</summary>
    public Option<double> DistanceOption { get; } = ParameterOptions.Number(Parameters.Distance, 1000, "Here the observer's r0, where the ray starts.");

    /// <summary>Gets --inclination.</summary>
    public Option<double> InclinationOption { get; } = ParameterOptions.Number(Parameters.Inclination, 80, "Here the observer's theta0.");

    /// <summary>Gets --alpha.</summary>
    public Option<double?> AlphaOption { get; } = new("--alpha")
    {
        Description = "Bardeen image-plane x of the ray, in M, positive to the observer's right (toward +phi); lambda = -alpha sin(theta0).",
    };

    /// <summary>Gets --beta.</summary>
    public Option<double?> BetaOption { get; } = new("--beta")
    {
        Description = "Bardeen image-plane y of the ray, in M, positive toward the north pole; eta = beta^2 + (alpha^2 - a^2) cos^2(theta0).",
    };

    /// <summary>Gets --disc-inner.</summary>
    public Option<double?> DiscInnerOption { get; } = ParameterOptions.OptionalNumber(Parameters.DiscInner, "the prograde ISCO of |a| when there is a disc", "Alone, it makes a disc with no outer edge.");

    /// <summary>Gets --disc-outer.</summary>
    public Option<double?> DiscOuterOption { get; } = ParameterOptions.OptionalNumber(Parameters.DiscOuter, "no disc", "Without --disc-inner or --disc-outer there is no disc.");

    /// <summary>Gets --tolerance.</summary>
    public Option<double> ToleranceOption { get; } = ParameterOptions.Number(
        Parameters.Tolerance,
        TraceSettings.DefaultTolerance,
        help: "Absolute and relative tolerance of the Cash-Karp step control. A batch line's own tolerance wins.",
        range: FormattableString.Invariant($"{TraceSettings.MinTolerance:R} to {TraceSettings.MaxTolerance:R}"));

    /// <summary>Gets --max-steps.</summary>
    public Option<int> MaxStepsOption { get; } = ParameterOptions.Whole(Parameters.MaxSteps, TraceSettings.DefaultMaxSteps, "Step budget per ray; a ray that needs more ends as 'undetermined'.");

    /// <summary>Gets --input.</summary>
    public Option<FileInfo?> InputOption { get; } = new("--input")
    {
        Description = "Trace a batch: a JSON-lines file, each line {id, spin, distance, inclination, alpha, beta[, discInner, discOuter, tolerance]}. Prints one JSON line per line, in order.",
        HelpName = "FILE.jsonl",
    };

    /// <summary>Gets --sample.</summary>
    public Option<bool> SampleOption { get; } = new("--sample")
    {
        Description = "Trace the built-in sample batch (a row across the default scene and a few hard rays).",
    };

    /// <summary>Gets --path.</summary>
    public Option<FileInfo?> PathOption { get; } = new("--path")
    {
        Description = "Single ray only: write the ray's points (mino, r, theta, phi, x, y, z) as CSV for plotting (only a regular file is replaced).",
        HelpName = "FILE.csv",
    };

    /// <summary>Gets --packets (batches only).</summary>
    public Option<string> PacketsOption { get; } = PacketChoice.Create();

    /// <summary>Gets --threads.</summary>
    public Option<int> ThreadsOption { get; } = new("--threads")
    {
        Description = "Threads for a batch; 0 (the default) means all cores, as for every command. Results do not depend on it.",
        DefaultValueFactory = _ => 0,
    };

    private static string OptionName(string? field) => field switch
    {
        "discInner" => "--disc-inner",
        "discOuter" => "--disc-outer",
        null => "input",
        _ => "--" + field,
    };

    /// <summary>Gets --output.</summary>
    public Option<FileInfo?> OutputOption { get; } = new("--output", "-o") { Description = "Write the results (one JSON object a ray, as on standard output) to this file instead: written whole to a temporary file, then renamed into place.", HelpName = "FILE.jsonl" };

    private int Execute(ParseResult parse)
    {
        FileInfo? resultsFile = parse.GetValue(OutputOption);
        if (resultsFile is not null)
        {
            OutputFiles.Check("--output", resultsFile, parse.GetValue(InputOption) is FileInfo given ? FilmFiles.OfInputs((given.FullName, "the --input batch")) : null);
        }

        TextWriter output = resultsFile is null ? parse.InvocationConfiguration.Output : new StringWriter(CultureInfo.InvariantCulture) { NewLine = "\n" };
        int code = Trace(parse, output);
        if (resultsFile is not null)
        {
            AtomicFile.WriteAllText(resultsFile.FullName, output.ToString()!);
        }

        return code;
    }

    private int Trace(ParseResult parse, TextWriter output)
    {
        TextWriter error = parse.InvocationConfiguration.Error;
        FileInfo? input = parse.GetValue(InputOption);
        bool sample = parse.GetValue(SampleOption);
        FileInfo? path = parse.GetValue(PathOption);
        double? alpha = parse.GetValue(AlphaOption);
        double? beta = parse.GetValue(BetaOption);
        int threads = parse.GetValue(ThreadsOption);
        var settings = new TraceSettings(parse.GetValue(ToleranceOption), parse.GetValue(MaxStepsOption), TraceSettings.DefaultHorizonMargin);

        if (TraceSettings.CheckTolerance(settings.Tolerance) is string toleranceError)
        {
            throw new UsageException("--tolerance: " + toleranceError);
        }

        if (TraceSettings.CheckMaxSteps(settings.MaxSteps) is string stepsError)
        {
            throw new UsageException("--max-steps: " + stepsError);
        }

        if (RenderSettings.CheckThreads(threads) is string threadsError)
        {
            throw new UsageException("--threads: " + threadsError);
        }

        threads = RenderSettings.ResolveThreads(threads);

        int modes = (input is null ? 0 : 1) + (sample ? 1 : 0) + (alpha.HasValue || beta.HasValue ? 1 : 0);
        if (modes != 1)
        {
            throw new UsageException("give either --alpha and --beta (one ray), --input FILE.jsonl (a batch), or --sample");
        }

        if (path is not null && (input is not null || sample))
        {
            throw new UsageException("--path: only for a single ray (--alpha, --beta)");
        }

        if (path is not null)
        {
            OutputFiles.Check("--path", path);
        }

        if (input is not null)
        {
            if (!input.Exists)
            {
                throw new UsageException($"--input: file not found: {input.FullName}");
            }

            return RunBatch(File.ReadLines(input.FullName), input.FullName, settings, threads, parse.GetValue(PacketsOption)!, output, error);
        }

        if (sample)
        {
            return RunBatch(SampleRays.Lines(), "sample", settings, threads, parse.GetValue(PacketsOption)!, output, error);
        }

        if (!alpha.HasValue || !beta.HasValue)
        {
            throw new UsageException(alpha.HasValue ? "--beta: required with --alpha" : "--alpha: required with --beta");
        }

        var request = new RayRequest(
            parse.GetValue(SpinOption),
            parse.GetValue(DistanceOption),
            parse.GetValue(InclinationOption),
            alpha.Value,
            beta.Value,
            parse.GetValue(DiscInnerOption),
            parse.GetValue(DiscOuterOption),
            null);
        // The ray's geometry is built once, while it is checked, and traced as built.
        if (request.Prepare(settings, out RayStart start, out TraceBounds bounds) is { } problem)
        {
            output.WriteLine(RayJson.FormatError("null", problem.Field, problem.Message, 0));
            throw new UsageException($"{OptionName(problem.Field)}: {problem.Message}");
        }
        if (path is null)
        {
            output.WriteLine(RayJson.FormatResult("null", RayTracer.Trace(start, bounds, settings)));
            return GravirayCli.ExitOk;
        }

        var recorder = new RayPathRecorder();
        RayResult result = RayTracer.Trace(start, bounds, settings, ref recorder);
        AtomicFile.WriteAllText(path.FullName, recorder.ToCsv(request.Spin));
        output.WriteLine(RayJson.FormatResult("null", result));
        error.WriteLine(string.Create(CultureInfo.InvariantCulture, $"wrote {Words.Plural(recorder.Points.Count, "point")} to {path.FullName}"));
        return GravirayCli.ExitOk;
    }

    /// <summary>The <c>graviray trace</c> command that traces exactly this ray (numbers round-trip).</summary>
    /// <param name="request">The ray.</param>
    /// <returns>The command line.</returns>
    public static string CommandLine(in RayRequest request)
    {
        var text = new System.Text.StringBuilder(FormattableString.Invariant(
            $"graviray trace --spin {request.Spin:R} --distance {request.Distance:R} --inclination {request.InclinationDegrees:R} --alpha {request.Alpha:R} --beta {request.Beta:R}"));
        if (request.DiscInner is double inner)
        {
            text.Append(FormattableString.Invariant($" --disc-inner {inner:R}"));
        }

        if (request.DiscOuter is double outer)
        {
            text.Append(FormattableString.Invariant($" --disc-outer {outer:R}"));
        }

        if (request.Tolerance is double tolerance)
        {
            text.Append(FormattableString.Invariant($" --tolerance {tolerance:R}"));
        }

        return text.ToString();
    }

    private static int RunBatch(IEnumerable<string> lines, string source, TraceSettings settings, int threads, string packetChoice, TextWriter output, TextWriter error)
    {
        BatchSummary summary = RayBatch.Run(
            lines,
            settings with { Packets = PacketChoice.Parse(packetChoice) },
            threads,
            output.WriteLine,
            p => error.WriteLine($"{source}:{p.LineNumber}: {p.Field}: {p.Message}"));
        error.WriteLine(string.Create(CultureInfo.InvariantCulture, $"traced {Words.Plural(summary.Rays, "ray")} ({summary.Undetermined} undetermined), rejected {Words.Plural(summary.Errors, "line")}"));
        return GravirayCli.ExitOk;
    }
}
