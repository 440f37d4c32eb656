using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Text;
using GraviRayTrace.Jobs;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Reports;

/// <summary>One frame of the film bench.</summary>
/// <param name="Frame">The frame.</param>
/// <param name="Distance">The camera's r.</param>
/// <param name="Seconds">Render time (wall clock, all threads).</param>
/// <param name="Rays">Rays traced.</param>
/// <param name="Undetermined">Pixels left undetermined.</param>
/// <param name="Tolerance">The tolerance the frame was traced with.</param>
public sealed record FilmBenchRow(int Frame, double Distance, double Seconds, long Rays, long Undetermined, double Tolerance);

/// <summary>
/// <c>graviray bench film</c>: a fixed sample of frames spread evenly along a film (the 2015 path by default),
/// rendered as a worker would, timed, and projected onto the whole film on this machine.
/// </summary>
public static class FilmBench
{
    /// <summary>The frames of a sample: <paramref name="count"/> spread evenly from the first frame to the last.</summary>
    /// <param name="frameCount">Frames in the film.</param>
    /// <param name="count">Frames to sample.</param>
    /// <returns>The frames, in order.</returns>
    public static int[] Sample(int frameCount, int count)
    {
        count = Math.Clamp(count, 1, frameCount);
        return Enumerable.Range(0, count).Select(i => count == 1 ? 0 : (int)Math.Round((frameCount - 1) * (double)i / (count - 1))).Distinct().ToArray();
    }

    /// <summary>Renders and times the sample, after one untimed frame at a quarter of the size (the runtime's warm-up).</summary>
    /// <param name="job">The film.</param>
    /// <param name="frames">The frames.</param>
    /// <param name="threads">Threads (0: all cores).</param>
    /// <param name="tolerance">A tolerance for every frame instead of the film's, or null.</param>
    /// <param name="packets">The registers rays are traced in (null: the machine's).</param>
    /// <param name="textures">Loads a scene's textures.</param>
    /// <param name="done">Called after each frame.</param>
    /// <returns>One row per frame.</returns>
    public static IReadOnlyList<FilmBenchRow> Run(RenderJob job, IReadOnlyList<int> frames, int threads, double? tolerance, PacketWidth? packets, Func<SceneDescription, (Texture? Sky, Texture? Disc)> textures, Action<FilmBenchRow> done)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(frames);
        ArgumentNullException.ThrowIfNull(textures);
        ArgumentNullException.ThrowIfNull(done);
        var rows = new List<FilmBenchRow>();
        if (frames.Count > 0)
        {
            // One untimed frame first, at a quarter of the size: a worker renders its frames in one process, so the
            // runtime's warm-up (the JIT's tiering; about a fifth of a second on the cold process's first frame) is
            // paid once a film, not once a frame, and the projection should not charge it to every frame.
            (SceneDescription scene, RenderSettings settings) = job.Frame(frames[0], threads);
            (Texture? sky, Texture? disc) = textures(scene);
            var small = settings with { Width = Math.Max(1, settings.Width / 4), Height = Math.Max(1, settings.Height / 4), Packets = packets };
            new FrameRenderer(tolerance is double t ? scene with { Tolerance = t } : scene, small, sky, disc).Render();
        }

        foreach (int frame in frames)
        {
            (SceneDescription scene, RenderSettings settings) = job.Frame(frame, threads);
            if (tolerance is double t)
            {
                scene = scene with { Tolerance = t };
            }

            (Texture? sky, Texture? disc) = textures(scene);
            var renderer = new FrameRenderer(scene, settings with { Packets = packets }, sky, disc);
            Frame image = renderer.Render();
            var row = new FilmBenchRow(frame, scene.ViewDistance, image.Report.Elapsed.TotalSeconds, image.Report.Rays, image.Report.Undetermined, renderer.Camera.Tolerance);
            rows.Add(row);
            done(row);
        }

        return rows;
    }

    /// <summary>The machine, as the report names it: CPU model, cores, OS and runtime.</summary>
    /// <returns>One line.</returns>
    public static string Machine()
    {
        string cpu = Environment.GetEnvironmentVariable("PROCESSOR_IDENTIFIER") ?? "unknown CPU";
        try
        {
            if (File.Exists("/proc/cpuinfo"))
            {
                cpu = File.ReadLines("/proc/cpuinfo").FirstOrDefault(l => l.StartsWith("model name", StringComparison.Ordinal))?.Split(':', 2)[1].Trim() ?? cpu;
            }
        }
        catch (IOException)
        {
            // The name is a courtesy; the count and the times are what matter.
        }

        return string.Create(CultureInfo.InvariantCulture, $"{cpu}, {Environment.ProcessorCount} cores, {System.Runtime.InteropServices.RuntimeInformation.OSDescription}, .NET {Environment.Version}");
    }

    /// <summary>The report as Markdown: a row per frame, the mean and the projection.</summary>
    /// <param name="job">The film.</param>
    /// <param name="rows">The rows.</param>
    /// <param name="threads">Threads used (0: all cores).</param>
    /// <param name="tolerance">The tolerance given, or null for the film's own.</param>
    /// <param name="packets">What the rays were traced in.</param>
    /// <returns>Markdown.</returns>
    public static string ToMarkdown(RenderJob job, IReadOnlyList<FilmBenchRow> rows, int threads, double? tolerance, string packets)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(rows);
        int filmFrames = job.Generator.FrameCount(job.Fps);
        double mean = rows.Average(r => r.Seconds);
        var text = new StringBuilder();
        text.Append(CultureInfo.InvariantCulture, $"Film bench: {Path.GetFileName(job.Path)} ({job.Generator.Name}), {job.Render.Width} x {job.Render.Height} {job.Render.Quality}, tolerance {(tolerance is double t ? t.ToString("0e0", CultureInfo.InvariantCulture) : job.BaseScene.Tolerance is double own ? own.ToString("0e0", CultureInfo.InvariantCulture) + " (the film's)" : "from each frame's pixels")}, {(threads == 0 ? Environment.ProcessorCount : threads)} threads\n");
        text.Append(CultureInfo.InvariantCulture, $"Machine: {Machine()}\nPackets: {packets}\nEach frame timed alone (render only), after one untimed frame at a quarter of the size (the runtime's warm-up, which a worker pays once)\n\n");
        text.Append("| frame | r | tolerance | seconds | rays | rays/s | undetermined |\n|---|---|---|---|---|---|---|\n");
        foreach (FilmBenchRow r in rows)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {r.Frame} | {r.Distance:0.#} | {r.Tolerance:0.0e0} | {r.Seconds:F2} | {r.Rays} | {r.Rays / Math.Max(r.Seconds, 1e-9):F0} | {r.Undetermined} |\n");
        }

        text.Append(CultureInfo.InvariantCulture, $"\nMean {mean:F2} s per frame over {Words.Plural(rows.Count, "frame")}: the film's {filmFrames} frames would take {mean * filmFrames / 3600:F1} hours on this machine.\n");
        return text.ToString();
    }
}
