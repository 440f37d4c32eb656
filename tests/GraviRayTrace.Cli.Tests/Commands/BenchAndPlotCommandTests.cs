using System;
using System.Globalization;
using System.IO;
using System.Linq;
using SixLabors.ImageSharp;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

[Collection("worker processes")] // heavy: not beside the process tests, so timings stay meaningful
public sealed class BenchAndPlotCommandTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-bench-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void TheQuickAccuracyBenchWritesItsFilesAndItsNumbersMakeSense()
    {
        CliRun run = CliRunner.Run("bench", "accuracy", "--quick", "--runs", "1", "--output", _folder);
        Assert.True(run.ExitCode == 0, run.Error);
        foreach (string name in new[] { "accuracy.md", "accuracy.csv", "rays-error-vs-time.png", "frames-error-vs-time.png", "time-per-quality.png" })
        {
            Assert.True(new FileInfo(Path.Combine(_folder, name)).Length > 100, name);
        }

        using (Image chart = Image.Load(Path.Combine(_folder, "rays-error-vs-time.png")))
        {
            Assert.Equal(800, chart.Width);
        }

        string[][] rows = File.ReadAllLines(Path.Combine(_folder, "accuracy.csv")).Skip(1).Select(l => l.Split(',')).ToArray();
        double D(string s) => double.Parse(s, CultureInfo.InvariantCulture);

        // The reference is tighter than every setting it judges.
        Assert.All(rows.Where(r => r[0] is "ray" or "frame"), r => Assert.True(D(r[3]) < D(r[2]), $"{r[1]}: reference {r[3]} vs setting {r[2]}"));

        // The error falls as the tolerance tightens, for every ray class, and costs more steps.
        foreach (var group in rows.Where(r => r[0] == "ray").GroupBy(r => r[1]))
        {
            string[][] ordered = group.OrderByDescending(r => D(r[2])).ToArray();
            Assert.True(D(ordered[^1][8]) < D(ordered[0][8]) * 1e-4, $"{group.Key}: error {ordered[0][8]} at the loosest, {ordered[^1][8]} at the tightest");
            for (int i = 1; i < ordered.Length; i++)
            {
                Assert.True(D(ordered[i][8]) < D(ordered[i - 1][8]), $"{group.Key}: error must fall from {ordered[i - 1][2]} to {ordered[i][2]}");
                Assert.True(D(ordered[i][5]) > D(ordered[i - 1][5]), $"{group.Key}: steps must grow");
            }
        }

        // UltraHigh is the closest to the reference, Low the farthest.
        double Mean(string quality) => rows.Where(r => r[0] == "frame" && r[1] == quality).Average(r => D(r[8]));
        Assert.True(Mean("UltraHigh") < Mean("High") && Mean("High") < Mean("Medium") && Mean("Medium") < Mean("Low"));
        Assert.Contains("| generic (576) |", run.Output);
    }

    [Fact]
    public void TheFilmBenchSamplesTheFilmEvenlyAndProjectsItsTime()
    {
        string control = Path.Combine(_folder, "tiny.control");
        File.WriteAllText(control, "DefaultPath\nframes\n32 24\n25\nLow\n0 1\n");
        string report = Path.Combine(_folder, "film.md");
        CliRun run = CliRunner.Run("bench", "film", "--control", control, "--count", "3", "--threads", "1", "--output", report);
        Assert.True(run.ExitCode == 0, run.Error);

        // 5,682 frames at 25 fps: frames 0, 2840 and 5681, the first and last of the path and its middle.
        Assert.Contains("| 0 | 600 |", run.Output, StringComparison.Ordinal);
        Assert.Contains("| 2840 |", run.Output, StringComparison.Ordinal);
        Assert.Contains("| 5681 | 25.1 |", run.Output, StringComparison.Ordinal);
        Assert.Contains($"{Environment.ProcessorCount} cores", run.Output, StringComparison.Ordinal);
        Assert.Contains("after one untimed frame at a quarter of the size", run.Output, StringComparison.Ordinal);
        Assert.Matches(@"Mean \d+\.\d\d s per frame over 3 frames: the film's 5682 frames would take \d+\.\d hours", run.Output);
        Assert.Equal(run.Output[run.Output.IndexOf("Film bench", StringComparison.Ordinal)..].Replace("\r", string.Empty, StringComparison.Ordinal), File.ReadAllText(report));
        Assert.False(Directory.Exists(Path.Combine(_folder, "frames")), "the bench wrote frames");

        CliRun bad = CliRunner.Run("bench", "film", "--control", control, "--tolerance", "2");
        Assert.Equal(2, bad.ExitCode);
        Assert.Contains("--tolerance:", bad.Error, StringComparison.Ordinal);
    }

    [Fact]
    public void TheFilmBenchAsAWorkerTimesARenderProcessAndLeavesNothingBehind()
    {
        string control = Path.Combine(_folder, "tiny.control");
        File.WriteAllText(control, "DefaultPath\nframes\n32 24\n25\nHigh\nspin=0.5\n0 1\n");
        CliRun run = CliRunner.Run("bench", "film", "--control", control, "--count", "2", "--threads", "1", "--as-worker");
        Assert.True(run.ExitCode == 0, run.Error + run.Output);
        Assert.Contains("one `graviray render` process, 2 frames in", run.Output, StringComparison.Ordinal);
        Assert.Matches(@"\| 0 \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \|", run.Output);
        Assert.Matches(@"\| 5681 \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \|", run.Output);
        Assert.Equal(["tiny.control"], Directory.GetFileSystemEntries(_folder).Select(Path.GetFileName));

        CliRun mixed = CliRunner.Run("bench", "film", "--control", control, "--as-worker", "--packets", "off");
        Assert.Equal(2, mixed.ExitCode);
        Assert.Contains("--as-worker", mixed.Error, StringComparison.Ordinal);
    }

    [Fact]
    public void TheFilmBenchTracesTheSameRaysInEveryPacketWidth()
    {
        string control = Path.Combine(_folder, "tiny.control");
        File.WriteAllText(control, "DefaultPath\nframes\n32 24\n25\nHigh\n0 1\n");
        string Rays(string packets)
        {
            CliRun run = CliRunner.Run("bench", "film", "--control", control, "--count", "2", "--threads", "1", "--packets", packets);
            Assert.True(run.ExitCode == 0, run.Error);
            Assert.Contains(packets == "off" ? "Packets: off" : "Packets: 16 lanes in", run.Output, StringComparison.Ordinal);
            return string.Join(' ', System.Text.RegularExpressions.Regex.Matches(run.Output, @"\d+ rays").Select(m => m.Value));
        }

        string auto = Rays("auto");
        Assert.Equal(auto, Rays("off"));
        Assert.Equal(auto, Rays("256"));

        CliRun bad = CliRunner.Run("bench", "film", "--control", control, "--packets", "1024");
        Assert.Equal(2, bad.ExitCode);
        Assert.Contains("1024", bad.Error, StringComparison.Ordinal);
    }

    [Fact]
    public void PlotRaysDrawsTheFanAndWritesItsPoints()
    {
        string png = Path.Combine(_folder, "fan.png");
        CliRun run = CliRunner.Run("plot-rays", "--spin", "0.7", "--distance", "25", "--inclination", "75", "--rays", "21", "--output", png);
        Assert.True(run.ExitCode == 0, run.Error);
        using (Image image = Image.Load(png))
        {
            Assert.Equal(900, image.Width);
        }

        string[] lines = File.ReadAllLines(Path.ChangeExtension(png, ".csv"));
        Assert.Equal("ray,beta,outcome,mino,r,theta,phi,x,z", lines[0]);
        string[] outcomes = lines.Skip(1).Select(l => l.Split(',')[2]).Distinct().Order().ToArray();
        Assert.Equal(new[] { "disc", "escaped", "horizon" }, outcomes);

        // Every ray starts at the camera: r = 25.
        Assert.All(lines.Skip(1).Where(l => l.Split(',')[3] == "0"), l => Assert.Equal(25, double.Parse(l.Split(',')[4], CultureInfo.InvariantCulture)));
    }

    [Fact]
    public void PlotRaysRejectsBadInput()
    {
        Assert.Equal(2, CliRunner.Run("plot-rays", "--spin", "1.2", "--output", Path.Combine(_folder, "x.png")).ExitCode);
        Assert.Equal(2, CliRunner.Run("plot-rays", "--distance", "1", "--output", Path.Combine(_folder, "x.png")).ExitCode);
        Assert.Empty(Directory.GetFiles(_folder));
    }
}
