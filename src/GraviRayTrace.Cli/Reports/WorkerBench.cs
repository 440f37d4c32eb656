using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Text;
using System.Text.RegularExpressions;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Cli.Reports;

/// <summary>One frame as a worker process rendered it: its own render time and when its claim and its end were logged.</summary>
/// <param name="Frame">The frame.</param>
/// <param name="Claimed">Seconds from the process's start to the claim's log line.</param>
/// <param name="Done">Seconds from the process's start to the frame's end (PNG written, control file updated).</param>
/// <param name="Render">The worker's own render time of the frame.</param>
internal readonly record struct WorkerFrame(int Frame, double Claimed, double Done, double Render);

/// <summary>What one worker process cost, from its start to its exit.</summary>
/// <param name="Seconds">Start to exit.</param>
/// <param name="ExitCode">The worker's exit code.</param>
/// <param name="Frames">Its frames, in the order it rendered them.</param>
internal sealed record WorkerRun(double Seconds, int ExitCode, IReadOnlyList<WorkerFrame> Frames)
{
    /// <summary>Gets the seconds a frame, start to exit.</summary>
    public double PerFrame => Frames.Count == 0 ? double.NaN : Seconds / Frames.Count;
}

/// <summary>
/// <c>bench film --as-worker</c>: the sampled frames rendered as a farm renders them, by one <c>graviray render</c>
/// process of this build on a control file of their own, timed from the process's start to its exit: the runtime's
/// start, the job's compile, the first frames' compilation, every frame's PNG and control-file update, all included
/// (<c>bench film</c> alone times each frame's render after a warm-up).
/// </summary>
internal static partial class WorkerBench
{
    /// <summary>Renders the frames in a worker process and times it.</summary>
    /// <param name="job">The film (its settings and textures are the worker's).</param>
    /// <param name="file">The film's control file as read (its header and settings are copied), or null for the built-in film.</param>
    /// <param name="frames">The frames.</param>
    /// <param name="threads">The worker's threads (0: all cores).</param>
    /// <returns>The run.</returns>
    public static WorkerRun Run(RenderJob job, ControlFile? file, IReadOnlyList<int> frames, int threads)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(frames);

        // Beside the film's own control file, so that its relative textures and scene file are found; a name of its
        // own, removed afterwards with its frames. The built-in film needs no file, so it goes to a temporary folder.
        string tag = string.Create(CultureInfo.InvariantCulture, $".graviray-bench-{Environment.ProcessId}");
        string folder = file is null ? Directory.CreateTempSubdirectory("graviray-bench-").FullName : Path.GetDirectoryName(job.Path)!;
        string control = Path.Combine(folder, tag + ".control"), output = Path.Combine(folder, tag + "-frames");
        try
        {
            File.WriteAllText(control, ControlText(file, tag + "-frames", frames));
            return Spawn(control, threads);
        }
        finally
        {
            File.Delete(control);
            foreach (string left in Directory.GetFiles(folder, tag + ".control*"))
            {
                File.Delete(left); // its lock and owner files, if a kill left them
            }

            if (Directory.Exists(output))
            {
                Directory.Delete(output, recursive: true);
            }

            if (file is null)
            {
                Directory.Delete(folder, recursive: true);
            }
        }
    }

    /// <summary>The report's lines.</summary>
    /// <param name="run">The run.</param>
    /// <param name="filmFrames">The film's frame count, for the projection.</param>
    /// <param name="bench">The same frames' render times from the plain bench, where measured, for comparison.</param>
    /// <returns>Markdown.</returns>
    public static string ToMarkdown(WorkerRun run, int filmFrames, IReadOnlyDictionary<int, double>? bench = null)
    {
        ArgumentNullException.ThrowIfNull(run);
        var text = new StringBuilder();
        double firstClaim = run.Frames.Count > 0 ? run.Frames[0].Claimed : double.NaN;
        text.Append(CultureInfo.InvariantCulture, $"As a worker: one `graviray render` process, {run.Frames.Count} frames in {run.Seconds:F2} s from its start to its exit (exit code {run.ExitCode}): {run.PerFrame:F2} s a frame; its first claim after {firstClaim:F2} s.\n\n");
        text.Append("| frame | claimed at (s) | done at (s) | its render (s) | the rest of its time (s) |\n|---|---|---|---|---|\n");
        double previous = firstClaim;
        foreach (WorkerFrame f in run.Frames)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {f.Frame} | {f.Claimed:F2} | {f.Done:F2} | {f.Render:F2} | {f.Done - previous - f.Render:F2} |\n");
            previous = f.Done;
        }

        text.Append(CultureInfo.InvariantCulture, $"\nThe film's {filmFrames} frames at this rate: {filmFrames * run.PerFrame / 3600:F1} hours on this machine.\n");
        return text.ToString();
    }

    private static string ControlText(ControlFile? file, string outputFolder, IReadOnlyList<int> frames)
    {
        var text = new StringBuilder();
        IReadOnlyList<string> header = file is null
            ? ["DefaultPath", outputFolder, "1600 1200", "25", "High"]
            : [file.Header[0].Text, outputFolder, file.Header[2].Text, file.Header[3].Text, file.Header[4].Text];
        foreach (string line in header)
        {
            text.Append(line).Append('\n');
        }

        foreach (ControlSetting setting in file?.Settings ?? [])
        {
            if (setting.Key != RenderJob.FingerprintKey)
            {
                text.Append(setting.Key).Append('=').Append(setting.Value).Append('\n');
            }
        }

        foreach (int frame in frames)
        {
            text.Append(CultureInfo.InvariantCulture, $"{frame} 1\n");
        }

        return text.ToString();
    }

    /// <summary>This build's <c>render</c> on the control file, its log read line by line as it comes.</summary>
    private static WorkerRun Spawn(string control, int threads)
    {
        // This build: the graviray executable itself, else (run as 'dotnet graviray.dll', or hosted by a test) the dotnet
        // host with this assembly.
        string executable = Environment.ProcessPath ?? "dotnet", name = Path.GetFileNameWithoutExtension(executable);
        bool self = name.Equals("graviray", StringComparison.OrdinalIgnoreCase);
        string host = self || name.Equals("dotnet", StringComparison.OrdinalIgnoreCase) ? executable : Environment.GetEnvironmentVariable("DOTNET_HOST_PATH") ?? "dotnet";
        var start = new ProcessStartInfo(host) { RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false };
        if (!self)
        {
            // The framework-dependent build's assembly beside it (a single-file build runs itself, above).
            start.ArgumentList.Add(Path.Combine(AppContext.BaseDirectory, "graviray.dll"));
        }

        foreach (string argument in new[] { "render", control, "--threads", threads.ToString(CultureInfo.InvariantCulture), "--worker", "bench" })
        {
            start.ArgumentList.Add(argument);
        }

        var claimed = new Dictionary<int, double>();
        var frames = new List<WorkerFrame>();
        var watch = Stopwatch.StartNew();
        using Process process = Process.Start(start) ?? throw new IOException("could not start a worker process");
        process.ErrorDataReceived += (_, _) => { };
        process.BeginErrorReadLine();
        while (process.StandardOutput.ReadLine() is string line)
        {
            double at = watch.Elapsed.TotalSeconds;
            if (Claim().Match(line) is { Success: true } c)
            {
                claimed[int.Parse(c.Groups[1].Value, CultureInfo.InvariantCulture)] = at;
            }
            else if (Done().Match(line) is { Success: true } d)
            {
                int frame = int.Parse(d.Groups[1].Value, CultureInfo.InvariantCulture);
                frames.Add(new WorkerFrame(frame, claimed.GetValueOrDefault(frame, double.NaN), at, double.Parse(d.Groups[2].Value, CultureInfo.InvariantCulture)));
            }
        }

        process.WaitForExit();
        return new WorkerRun(watch.Elapsed.TotalSeconds, process.ExitCode, frames);
    }

    [GeneratedRegex(@" frame (\d+): claimed")]
    private static partial Regex Claim();

    [GeneratedRegex(@" frame (\d+): done in ([0-9.]+) s")]
    private static partial Regex Done();
}
