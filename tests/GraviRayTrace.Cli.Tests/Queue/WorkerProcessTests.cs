using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Linq;
using System.Text.RegularExpressions;
using GraviRayTrace.Queue;
using SixLabors.ImageSharp;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Queue;

/// <summary>The frame queue with real processes and real files in a temporary folder.</summary>
[Collection("worker processes")]
public sealed partial class WorkerProcessTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-queue-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Control => Path.Combine(_folder, "film.control");

    private string FramePng(int frame) => GraviRayTrace.Jobs.RenderJob.FramePath(Path.Combine(_folder, "frames"), frame);

    private void Init(string size, string quality, string frames)
    {
        string[] wh = size.Split('x');
        (int code, string output) = Worker.Run(null, "control", "init", Control, "--width", wh[0], "--height", wh[1], "--quality", quality, "--frames", frames);
        Assert.True(code == 0, output);
    }

    private ControlFile Read() => ControlFile.Parse(File.ReadAllText(Control), Control);

    private byte[] Still(int frame, string size, string quality)
    {
        string[] wh = size.Split('x');
        string path = Path.Combine(_folder, $"still{frame}.png");
        (int code, string output) = Worker.Run(null, "still", "--scene", "DefaultPath", "--frame", frame.ToString(System.Globalization.CultureInfo.InvariantCulture), "--fps", "25", "--width", wh[0], "--height", wh[1], "--quality", quality, "--output", path);
        Assert.True(code == 0, output);
        return Pixels(path);
    }

    /// <summary>
    /// A PNG's pixels: a still of the path records the path's frame, a worker's frame its control file as well, so the
    /// two files differ in their text chunks only. (<c>still --control</c> gives a worker's bytes exactly: tested below.)
    /// </summary>
    private static byte[] Pixels(string png)
    {
        using Image<SixLabors.ImageSharp.PixelFormats.Rgb24> image = Image.Load<SixLabors.ImageSharp.PixelFormats.Rgb24>(png);
        byte[] pixels = new byte[image.Width * image.Height * 3];
        image.CopyPixelDataTo(pixels);
        return pixels;
    }

    [GeneratedRegex(@"frame (\d+): done")]
    private static partial Regex DoneLine();

    [Fact]
    public void ThreeWorkersFinishEveryFrameExactlyOnceAndMatchStill()
    {
        Init("96x72", "Medium", "0-5681:473");
        int[] frames = Read().Frames.Keys.ToArray();
        using Worker a = Worker.Start(null, "render", Control, "--worker", "a");
        using Worker b = Worker.Start(null, "render", Control, "--worker", "b");
        using Worker c = Worker.Start(null, "render", Control, "--worker", "c");
        Assert.Equal(0, a.Wait(TimeSpan.FromMinutes(2)));
        Assert.Equal(0, b.Wait(TimeSpan.FromMinutes(2)));
        Assert.Equal(0, c.Wait(TimeSpan.FromMinutes(2)));

        int[] rendered = new[] { a, b, c }.SelectMany(w => DoneLine().Matches(w.Output).Select(m => int.Parse(m.Groups[1].Value, System.Globalization.CultureInfo.InvariantCulture))).Order().ToArray();
        Assert.Equal(frames, rendered);
        Assert.All(Read().Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status));
        foreach (int frame in new[] { frames[0], frames[5], frames[^1] })
        {
            Assert.Equal(Still(frame, "96x72", "Medium"), Pixels(FramePng(frame)));
        }
    }

    [Fact]
    public void FourWorkersOnAShareWhoseLocksDoNotExcludeLoseNothing()
    {
        // .NET skips flock altogether with this switch, as it does on a file system without locks (NFS nolock): before
        // the owner-file fallback, 4 workers made some 500 claims of 200 frames and left dozens processing.
        Init("4x4", "Low", "0-199");
        var noLocks = new Dictionary<string, string> { ["DOTNET_SYSTEM_IO_DISABLEFILELOCKING"] = "1" };
        Worker[] workers = Enumerable.Range(0, 4).Select(i => Worker.Start(noLocks, "render", Control, "--worker", $"w{i}")).ToArray();
        try
        {
            Assert.All(workers, w => Assert.True(w.Wait(TimeSpan.FromMinutes(3)) == 0, w.Output));
            int[] rendered = workers.SelectMany(w => DoneLine().Matches(w.Output).Select(m => int.Parse(m.Groups[1].Value, System.Globalization.CultureInfo.InvariantCulture))).Order().ToArray();
            Assert.Equal(Enumerable.Range(0, 200), rendered); // each frame claimed and rendered exactly once
            Assert.All(Read().Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status));
            Assert.All(Enumerable.Range(0, 200), f => Assert.True(File.Exists(FramePng(f))));
            Assert.Contains(workers, w => w.Output.Contains("does not exclude other processes", StringComparison.Ordinal));
            Assert.True(File.Exists(Control + ".lock.fallback"));
            Assert.False(File.Exists(Control + ".lock.owner")); // released by the last holder
        }
        finally
        {
            foreach (Worker w in workers)
            {
                w.Dispose();
            }
        }
    }

    [Fact]
    public void StillRendersOneFrameOfAControlFileBitIdenticalToTheWorkers()
    {
        // Settings beyond the header (spin, effects, a disc edge) must carry over too.
        Init("48x36", "High", "0-5681:2840");
        string text = File.ReadAllText(Control).Replace("High\n", "High\nspin=-0.5\ndiscOuter=16\neffects=disc,sky,redshift\n", StringComparison.Ordinal);
        File.WriteAllText(Control, text);
        (int code, string output) = Worker.Run(null, "render", Control, "--frames", "2840");
        Assert.True(code == 0, output);
        string still = Path.Combine(_folder, "one.png");
        CliRun run = CliRunner.Run("still", "--control", Control, "--frame", "2840", "--threads", "1", "-o", still);
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Equal(File.ReadAllBytes(FramePng(2840)), File.ReadAllBytes(still));

        CliRun mixed = CliRunner.Run("still", "--control", Control, "--frame", "2840", "--spin", "0.3", "-o", still);
        Assert.Equal(2, mixed.ExitCode);
        Assert.Contains("do not give --spin", mixed.Error);
        Assert.Equal(2, CliRunner.Run("still", "--control", Control, "-o", still).ExitCode);
    }

    [Fact]
    public void AKilledWorkersFrameIsFinishedByAnotherAfterItsLeaseLapses()
    {
        Init("128x96", "UltraHigh", "5000");
        using Worker doomed = Worker.Start(null, "render", Control, "--worker", "doomed", "--lease", "6", "--threads", "1");
        Worker.WaitUntil(() => File.ReadAllText(Control).Contains("5000 2 doomed", StringComparison.Ordinal), TimeSpan.FromSeconds(30), "the claim");
        doomed.Kill(); // SIGKILL mid-frame: no chance to hand the frame back
        doomed.Wait(TimeSpan.FromSeconds(10));
        Assert.Equal(FrameStatus.Processing, Read().Frames[5000].Status);
        Assert.False(File.Exists(FramePng(5000)));

        // A scheduler's worker leaves at once (within the dead worker's 6 s lease); by default a worker stays until
        // the lease lapses and finishes the film.
        (int idleCode, string idleOutput) = Worker.Run(null, "render", Control, "--worker", "idle", "--exit-when-idle");
        Assert.True(idleCode == 0, idleOutput);
        Assert.Contains("other workers are finishing the rest", idleOutput);
        Assert.Equal(FrameStatus.Processing, Read().Frames[5000].Status);

        (int code, string output) = Worker.Run(null, "render", Control, "--worker", "rescuer", "--lease", "2");
        Assert.True(code == 0, output);
        Assert.Contains("frame 5000: done", output);
        Assert.Equal(FrameStatus.Finished, Read().Frames[5000].Status);
        Assert.Equal(Still(5000, "128x96", "UltraHigh"), Pixels(FramePng(5000)));
    }

    [Fact]
    public void SigtermHandsTheFrameBackAtOnce()
    {
        Init("128x96", "UltraHigh", "5000");
        using Worker worker = Worker.Start(null, "render", Control, "--worker", "polite", "--threads", "1");
        Worker.WaitUntil(() => File.ReadAllText(Control).Contains("5000 2 polite", StringComparison.Ordinal), TimeSpan.FromSeconds(30), "the claim");
        worker.Terminate();
        Assert.Equal(130, worker.Wait(TimeSpan.FromSeconds(30)));
        Assert.Equal(FrameEntry.Pending, Read().Frames[5000]);
        Assert.Contains("handed back", worker.Output);
    }

    [Fact]
    public void SigtermWhileWaitingForOtherWorkersIsNotReportedAsDone()
    {
        // Nothing left to claim, but another worker's frame is processing: the worker waits, and SIGTERM ends the wait.
        // A scheduler reads exit 0 as "done"; the film is not.
        File.WriteAllText(Control, "DefaultPath\nframes\n16 12\n25\nLow\n0 2 other 2099-01-01T00:00:00.000Z\n");
        using Worker worker = Worker.Start(null, "render", Control);
        Worker.WaitUntil(() => worker.Output.Contains("waiting for frames other workers hold", StringComparison.Ordinal), TimeSpan.FromSeconds(30), "the wait");
        worker.Terminate();
        Assert.Equal(130, worker.Wait(TimeSpan.FromSeconds(30)));
    }

    [Fact]
    public void KillingWorkersAtEveryStepLosesAndCorruptsNothing()
    {
        // A worker dies (as by SIGKILL) at the k-th time it reaches each step of the claim and update protocol.
        // After every death the control file parses, every finished frame keeps its PNG, none is finished without
        // one; a last worker then finishes everything, bit-identical to a still.
        Init("48x36", "Low", "0-5681:2000");
        var finishedSoFar = new HashSet<int>();
        string[] steps = ["locked", "read", "temp-written", "written", "claimed", "rendered", "png-written", "finished"];
        int deaths = 0;
        foreach (string step in steps)
        {
            foreach (int k in new[] { 1, 2, 3 })
            {
                // --wait: the previous victim's frame is held until its 1 s lease lapses; take it over then. One frame
                // outlives many victims here, so --max-failures is raised (a third vanished holder would fail it).
                (int code, string output) = Worker.Run(new Dictionary<string, string> { ["GRAVIRAY_FAULT"] = $"{step}:{k}" }, "render", Control, "--lease", "1", "--wait", "--max-failures", "100");
                deaths += code != 0 ? 1 : 0;
                ControlFile file = Read();
                int[] finished = file.Frames.Where(f => f.Value.Status == FrameStatus.Finished).Select(f => f.Key).ToArray();
                Assert.True(finishedSoFar.IsSubsetOf(finished), $"{step}:{k} lost a finished frame");
                finishedSoFar.UnionWith(finished);
                foreach (int frame in finished)
                {
                    using Image image = Image.Load(FramePng(frame));
                    Assert.Equal(48, image.Width);
                }

                if (file.Frames.Values.All(e => e.Status == FrameStatus.Finished))
                {
                    // Start over, so every step is tried with work left to do.
                    Worker.Run(null, "control", "reset", Control, "--frames", "0-5681");
                    finishedSoFar.Clear();
                }
            }
        }

        Assert.True(deaths >= 20, $"only {deaths} of 24 workers died: the fault points were not reached");
        (int last, string lastOutput) = Worker.Run(null, "render", Control, "--lease", "1", "--wait", "--max-failures", "100");
        Assert.True(last == 0, lastOutput);
        ControlFile done = Read();
        Assert.All(done.Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status));
        Assert.Equal(Still(4000, "48x36", "Low"), Pixels(FramePng(4000)));

        // The dead workers' temporary files (killed at temp-written) were removed by the workers after them.
        string[] left = Directory.GetFiles(_folder, "*.tmp", SearchOption.AllDirectories);
        Assert.True(left.Length == 0, "temporary files left: " + string.Join(", ", left.Select(Path.GetFileName)));
    }

    [Fact]
    public void SchedulersChooseTheirFrames()
    {
        Init("48x36", "Low", "0-10");
        (int code, string output) = Worker.Run(null, "render", Control, "--frames", "1-9:4,10");
        Assert.True(code == 0, output);
        (int envCode, string envOutput) = Worker.Run(new Dictionary<string, string> { ["SLURM_ARRAY_TASK_ID"] = "7" }, "render", Control, "--frame-index-env", "SLURM_ARRAY_TASK_ID");
        Assert.True(envCode == 0, envOutput);
        int[] finished = Read().Frames.Where(f => f.Value.Status == FrameStatus.Finished).Select(f => f.Key).ToArray();
        Assert.Equal(new[] { 1, 5, 7, 9, 10 }, finished);
    }

    [Fact]
    public void AFrameThatKillsEveryWorkerIsMarkedFailedAfterMaxFailuresAndTheRestIsRendered()
    {
        // As a frame that ends the process (a generator's Environment.Exit, a stack overflow, out of memory): each
        // worker that renders frame 0 dies there. The fourth finds it claimed three times, gives it up, goes on.
        Init("16x12", "Low", "0,57");
        for (int victim = 0; victim < 3; victim++)
        {
            (int code, string output) = Worker.Run(new Dictionary<string, string> { ["GRAVIRAY_FAULT"] = "rendered:1" }, "render", Control, "--lease", "1", "--wait", "--frames", "0");
            Assert.True(code != 0, output);
        }

        (int last, string lastOutput) = Worker.Run(null, "render", Control, "--lease", "1", "--wait");
        Assert.True(last == 3, lastOutput); // finished what it could; frames it may render are failed
        ControlFile file = Read();
        Assert.Equal(FrameStatus.Failed, file.Frames[0].Status);
        Assert.Contains("claimed 3 times and never finished", file.Frames[0].Reason, StringComparison.Ordinal);
        Assert.Equal(FrameStatus.Finished, file.Frames[57].Status);
    }

    [Fact]
    public void AnExitZeroFromInsideAFrameIsNeverReportedAsSuccess()
    {
        // As a generator's Environment.Exit(0) in the middle of a frame: the film is not done, and a scheduler must
        // not read 0.
        Init("16x12", "Low", "0");
        (int code, string output) = Worker.Run(new Dictionary<string, string> { ["GRAVIRAY_FAULT"] = "exit0@rendered" }, "render", Control);
        Assert.Equal(1, code);
        Assert.Contains("before the command finished", output);
        Assert.Equal(FrameStatus.Processing, Read().Frames[0].Status); // its lease lapses; the claim counts as a try
    }

    [Fact]
    public void AGeneratorAssemblyThatIsAFifoIsRefusedWithoutHanging()
    {
        FileKindTestsFifo(Path.Combine(_folder, "Plugin.dll"));
        File.WriteAllText(Control, "My.Generator, Plugin\nframes\n16 12\n25\nLow\n0 1\n");
        (int code, string output) = Worker.Run(null, "control", "status", Control);
        Assert.Equal(2, code);
        Assert.Contains("Plugin.dll is a FIFO", output);
    }

    private static void FileKindTestsFifo(string path)
    {
        using Process mkfifo = Process.Start("mkfifo", path);
        mkfifo.WaitForExit();
        Assert.Equal(0, mkfifo.ExitCode);
    }

    [Fact]
    public void TenSavesInPlaceWhileThreeWorkersRenderLoseNoFrameLine()
    {
        // As Notepad, cp or a script saves while the farm renders: the file read as it stands, a comment added (with a
        // byte-order mark and CRLF line ends, as Windows writes), then truncate, the first half, fsync, a pause, the rest.
        Init("64x48", "High", "0-79");
        using Worker a = Worker.Start(null, "render", Control, "--worker", "a", "--threads", "1", "--lease", "60");
        using Worker b = Worker.Start(null, "render", Control, "--worker", "b", "--threads", "1", "--lease", "60");
        using Worker c = Worker.Start(null, "render", Control, "--worker", "c", "--threads", "1", "--lease", "60");
        var watch = Stopwatch.StartNew();
        for (int save = 1; save <= 10; save++)
        {
            string text = File.ReadAllText(Control).TrimStart('\uFEFF').Replace("\r\n", "\n", StringComparison.Ordinal);
            text = text.Replace("\nHigh\n", $"\nHigh\n# edited {save}\n", StringComparison.Ordinal).Replace("\n", "\r\n", StringComparison.Ordinal);
            byte[] bytes = [0xEF, 0xBB, 0xBF, .. System.Text.Encoding.UTF8.GetBytes(text)];
            using (var stream = new FileStream(Control, FileMode.Open, FileAccess.Write, FileShare.ReadWrite | FileShare.Delete))
            {
                stream.SetLength(0);
                stream.Write(bytes, 0, bytes.Length / 2);
                stream.Flush(flushToDisk: true);
                System.Threading.Thread.Sleep(50);
                stream.Write(bytes, bytes.Length / 2, bytes.Length - (bytes.Length / 2));
            }

            System.Threading.Thread.Sleep(100);
        }

        foreach (Worker worker in new[] { a, b, c })
        {
            int code = worker.Wait(TimeSpan.FromMinutes(2));
            Assert.True(code == 0, worker.Output);
        }

        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(60), "the farm waited out a lease");
        ControlFile file = Read();
        Assert.Equal(Enumerable.Range(0, 80), file.Frames.Keys.Order());
        Assert.All(file.Frames.Values, f => Assert.Equal(FrameStatus.Finished, f.Status));

        // The saves' own lines are kept too, but for a window of microseconds that no lock can close: an editor that
        // opens the file just before a worker renames its update over it and truncates it just after writes into the
        // replaced file. So they are counted here, not required.
        string final = File.ReadAllText(Control);
        Assert.Contains("# edited", final, StringComparison.Ordinal);
    }

    [Fact]
    public void AnIndexedJobRendersAFilmWhoseFramesDoNotStartAtZero()
    {
        // A Kubernetes Indexed Job or a Slurm array counts 0..count-1; the film lists 4400, 4410, ... 4450.
        Init("16x12", "Low", "4400-4450:10");
        (int code, string output) = Worker.Run(new Dictionary<string, string> { ["JOB_COMPLETION_INDEX"] = "2" }, "render", Control, "--frame-index-env", "JOB_COMPLETION_INDEX");
        Assert.True(code == 0, output);
        (int numberCode, string numberOutput) = Worker.Run(new Dictionary<string, string> { ["FRAME"] = "4450" }, "render", Control, "--frame-number-env", "FRAME");
        Assert.True(numberCode == 0, numberOutput);
        Assert.Equal(new[] { 4420, 4450 }, Read().Frames.Where(f => f.Value.Status == FrameStatus.Finished).Select(f => f.Key).ToArray());

        (int past, string pastOutput) = Worker.Run(new Dictionary<string, string> { ["JOB_COMPLETION_INDEX"] = "6" }, "render", Control, "--frame-index-env", "JOB_COMPLETION_INDEX");
        Assert.Equal(2, past);
        Assert.Contains("--frame-index-env: index 6 (JOB_COMPLETION_INDEX) is past the last of the 6 frames", pastOutput);
        Assert.DoesNotContain("--frames", pastOutput);
    }

    [Fact]
    public void BadControlFilesAreNamedByLineAndNeverModified()
    {
        string text = "DefaultPath\nframes\n160 120\n25\nLow\n0 1\n1 7\n";
        File.WriteAllText(Control, text);
        (int code, string output) = Worker.Run(null, "render", Control);
        Assert.Equal(2, code);
        Assert.Contains("film.control:7:", output);
        Assert.Equal(text, File.ReadAllText(Control));
    }

    [Fact]
    public void AnUnwritableOutputFolderIsAClearErrorAndChangesNothing()
    {
        Init("48x36", "Low", "0-2");
        File.WriteAllText(Path.Combine(_folder, "blocked"), "a file where the output folder should be");
        string text = File.ReadAllText(Control).Replace("\nframes\n", "\nblocked\n", StringComparison.Ordinal);
        File.WriteAllText(Control, text);
        (int code, string output) = Worker.Run(null, "render", Control);
        Assert.Equal(2, code);
        Assert.Contains("not writable", output);
        Assert.Equal(text, File.ReadAllText(Control));
    }

    [Fact]
    public void AFullDiskIsAClearErrorAndLeavesTheFileAsItWas()
    {
        Init("48x36", "Low", "0-2");
        string text = File.ReadAllText(Control);
        (int code, string output) = Worker.Run(new Dictionary<string, string> { ["GRAVIRAY_FAULT"] = "disk-full" }, "render", Control);
        Assert.Equal(1, code);
        Assert.Contains("No space left on device", output);
        Assert.Equal(text, File.ReadAllText(Control));
    }

    [Fact]
    public void ALockThatIsNeverReleasedIsAClearErrorAndLeavesTheFileAsItWas()
    {
        Init("48x36", "Low", "0-2");
        string text = File.ReadAllText(Control);
        using var held = new FileStream(Control + ".lock", FileMode.OpenOrCreate, FileAccess.ReadWrite, FileShare.None);
        (int code, string output) = Worker.Run(null, "render", Control, "--lock-timeout", "1");
        Assert.Equal(1, code);
        Assert.Contains("could not lock", output);
        Assert.Equal(text, File.ReadAllText(Control));
    }

    [Fact]
    public void StatusAndResetReportAndRepair()
    {
        Init("48x36", "Low", "0-3");
        string text = File.ReadAllText(Control).Replace("\n2 1\n", "\n2 2 ghost 2000-01-01T00:00:00.000Z\n", StringComparison.Ordinal);
        File.WriteAllText(Control, text);
        (int code, string status) = Worker.Run(null, "control", "status", Control);
        Assert.Equal(0, code);
        Assert.Contains("3 pending, 1 processing (1 stale), 0 finished", status);
        Assert.Contains("frame 2: ghost, lease lapsed", status);
        (int resetCode, string reset) = Worker.Run(null, "control", "reset", Control, "--stale");
        Assert.Equal(0, resetCode);
        Assert.Contains("1 frame returned to pending", reset);
        Assert.Equal(FrameEntry.Pending, Read().Frames[2]);
    }
}
