using System;
using System.IO;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>Inputs that used to stop the farm, crash a worker or be accepted: each a clear exit 2 that changes nothing.</summary>
public sealed class HostileInputTests : IDisposable
{
    // CRLF, a comment and a byte-order mark: a file nobody should see rewritten by a failed worker.
    private const string Control = "\uFEFFDefaultPath\r\nframes\r\n16 12\r\n25\r\nLow\r\n# keep me\r\nskyTexture=missing-sky.png\r\n0 1\r\n57 1\r\n";

    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-hostile-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Path0 => Path.Combine(_folder, "x.control");

    /// <summary>A FIFO made with mkfifo(1) (.NET has no API for one).</summary>
    private static string MakeFifo(string path)
    {
        using System.Diagnostics.Process mkfifo = System.Diagnostics.Process.Start("mkfifo", path);
        mkfifo.WaitForExit();
        Assert.Equal(0, mkfifo.ExitCode);
        return path;
    }

    [Theory]
    [InlineData("--worker", "a=b")]
    [InlineData("--worker", "two words")]
    [InlineData("--lease", "1e9")]
    [InlineData("--lease", "1e300")]
    [InlineData("--lease", "NaN")]
    [InlineData("--lock-timeout", "NaN")]
    [InlineData("--lock-timeout", "1e300")]
    [InlineData("--frames", "9")]
    public void BadRenderOptionsExitWithTwoAndLeaveTheControlFileAsItWas(string option, string value)
    {
        File.WriteAllText(Path0, Control.Replace("skyTexture=missing-sky.png\r\n", string.Empty, StringComparison.Ordinal));
        byte[] before = File.ReadAllBytes(Path0);
        CliRun run = CliRunner.Run("render", Path0, option, value);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(option, run.Error);
        Assert.Equal(before, File.ReadAllBytes(Path0));
    }

    [Fact]
    public void MissingFramesAreNamed()
    {
        File.WriteAllText(Path0, Control.Replace("skyTexture=missing-sky.png\r\n", string.Empty, StringComparison.Ordinal));
        CliRun run = CliRunner.Run("render", Path0, "--frames", "0,9,10");
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("9, 10", run.Error);
    }

    [Fact]
    public void ABadTextureStopsTheWorkerBeforeItClaimsAndTheFileKeepsEveryByte()
    {
        File.WriteAllText(Path0, Control);
        byte[] before = File.ReadAllBytes(Path0);
        CliRun run = CliRunner.Run("render", Path0);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("missing-sky.png", run.Error);
        Assert.Equal(before, File.ReadAllBytes(Path0));
    }

    [Theory]
    [InlineData("--fps", "Infinity")]
    [InlineData("--fps", "NaN")]
    [InlineData("--quality", "7")]
    [InlineData("--set", "spin=0.5\n0 3")]
    [InlineData("--width", "0")]
    public void BadControlInitOptionsExitWithTwoAndWriteNothing(string option, string value)
    {
        CliRun run = CliRunner.Run("control", "init", Path0, "--frames", "0-3", option, value);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(option, run.Error);
        Assert.DoesNotContain(":0:", run.Error); // no line of a file that does not exist
        Assert.False(File.Exists(Path0));
    }

    [Theory]
    [InlineData("still", "--quality", "7")]
    [InlineData("plot-rays", "--beta-max", "NaN")]
    [InlineData("plot-rays", "--extent", "NaN")]
    public void BadNumbersAreRefused(string command, string option, string value)
    {
        CliRun run = CliRunner.Run(command, "--output", Path.Combine(_folder, "out.png"), option, value);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(option, run.Error);
        Assert.Empty(Directory.GetFiles(_folder));
    }

    [Theory]
    [InlineData("--view-distance", "1.2e77")]
    [InlineData("--distance", "1e13")]
    [InlineData("--view-angle", "1e300")]
    [InlineData("--camera-tilt", "-1e7")]
    [InlineData("--disc-outer", "1e300")]
    public void SceneNumbersBeyondExactArithmeticAreRefusedNotTracedForever(string option, string value)
    {
        CliRun run = CliRunner.Run("still", "--output", Path.Combine(_folder, "far.png"), "--width", "4", "--height", "4", option, value);
        Assert.Equal(2, run.ExitCode);
        Assert.StartsWith("error: " + option + ":", run.Error);
        Assert.Empty(Directory.GetFiles(_folder));
    }

    [Fact]
    public void ControlInitKeepsTheOutputInsideTheControlFilesFolderUnlessAllowed()
    {
        CliRun refused = CliRunner.Run("control", "init", Path0, "--frames", "0-3", "--output", "../frames");
        Assert.Equal(2, refused.ExitCode);
        Assert.StartsWith("error: --output: the output folder must be inside", refused.Error);
        Assert.False(File.Exists(Path0));
        CliRun allowed = CliRunner.Run("control", "init", Path0, "--frames", "0-3", "--output", "../frames", "--allow-outside");
        Assert.True(allowed.ExitCode == 0, allowed.Error);
    }

    [Fact]
    public void AnOutputThatIsAFolderIsABadOptionNotAnInternalError()
    {
        CliRun still = CliRunner.Run("still", "--output", _folder, "--width", "8", "--height", "6");
        Assert.Equal(2, still.ExitCode);
        Assert.Contains("--output", still.Error);
        Assert.DoesNotContain(".tmp", still.Error);

        CliRun trace = CliRunner.Run("trace", "--alpha", "3", "--beta", "2", "--path", Path.Combine(_folder, "none", "x.csv"));
        Assert.Equal(2, trace.ExitCode);
        Assert.Contains("--path", trace.Error);
    }

    [Fact]
    public void DashWritesThePngToStandardOutputAndTheReportToStandardError()
    {
        (CliRun run, byte[] png) = CliRunner.RunBinary("still", "-o", "-", "--width", "8", "--height", "6", "--quality", "Low");
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Equal(new byte[] { 0x89, (byte)'P', (byte)'N', (byte)'G' }, png[..4]);
        Assert.StartsWith("standard output: 8x6 Low", run.Error);
        Assert.False(File.Exists("-"));
        string here = Path.Combine(_folder, "still.png");
        Assert.Equal(0, CliRunner.Run("still", "-o", here, "--width", "8", "--height", "6", "--quality", "Low").ExitCode);
        Assert.Equal(File.ReadAllBytes(here), png); // the same bytes either way
    }

    [Fact]
    public void AFifoALinkOrADeviceAtAnOutputPathIsRefusedAndLeftAsItIs()
    {
        string fifo = MakeFifo(Path.Combine(_folder, "out.png"));
        string target = Path.Combine(_folder, "target.png");
        File.WriteAllText(target, "keep");
        string link = Path.Combine(_folder, "link.png");
        File.CreateSymbolicLink(link, target);
        foreach (string path in new[] { fifo, link, "/dev/null" })
        {
            CliRun run = CliRunner.Run("still", "-o", path, "--width", "4", "--height", "4", "--quality", "Low");
            Assert.Equal(2, run.ExitCode);
            Assert.StartsWith($"error: --output: {path} is a", run.Error);
        }

        Assert.Equal(GraviRayTrace.IO.FileKind.Special, GraviRayTrace.IO.FileKinds.Of(fifo, followLinks: false));
        Assert.Equal(GraviRayTrace.IO.FileKind.Special, GraviRayTrace.IO.FileKinds.Of("/dev/null", followLinks: false));
        Assert.Equal("keep", File.ReadAllText(target));

        CliRun trace = CliRunner.Run("trace", "--alpha", "3", "--beta", "2", "--path", fifo);
        Assert.Equal(2, trace.ExitCode);
        Assert.StartsWith("error: --path:", trace.Error);
    }

    [Fact]
    public async System.Threading.Tasks.Task AFifoAsControlFileOrCatalogueIsRefusedNotWaitedOn()
    {
        string fifo = MakeFifo(Path0);
        System.Threading.Tasks.Task<CliRun[]> runs = System.Threading.Tasks.Task.Run(() => new[]
        {
            CliRunner.Run("control", "status", fifo),
            CliRunner.Run("render", fifo),
            CliRunner.Run("texture", "sky", "--catalogue", fifo, "--output", Path.Combine(_folder, "sky.png")),
        });
        Assert.True(await System.Threading.Tasks.Task.WhenAny(runs, System.Threading.Tasks.Task.Delay(TimeSpan.FromSeconds(60))) == runs, "a command waited on a FIFO");
        Assert.All(await runs, r => Assert.Equal(2, r.ExitCode));
        Assert.All(await runs, r => Assert.Contains("FIFO", r.Error));
        Assert.False(File.Exists(Path.Combine(_folder, "sky.png")));
    }

    [Fact]
    public void ACatalogueThatIsNotOneIsABadOption()
    {
        string sky = Path.Combine(_folder, "sky.png");
        CliRun run = CliRunner.Run("texture", "sky", "--catalogue", "/etc/hostname", "--output", sky);
        Assert.Equal(2, run.ExitCode);
        Assert.StartsWith("error: --catalogue: /etc/hostname:1: expected hip,ra,dec,mag,bv", run.Error);
        Assert.False(File.Exists(sky));
    }

    [Fact]
    public void AFolderWhereAFramesPngGoesFailsThatFrameAndTheWorkerGoesOn()
    {
        File.WriteAllText(Path0, Control.Replace("skyTexture=missing-sky.png\r\n", string.Empty, StringComparison.Ordinal));
        Directory.CreateDirectory(Path.Combine(_folder, "frames", "frame00057.png"));
        CliRun run = CliRunner.Run("render", Path0, "--worker", "w1");
        Assert.True(run.ExitCode == GravirayCli.ExitFramesFailed, run.Output + run.Error);
        Assert.Contains("frame 57 failed:", run.Output);
        Assert.True(File.Exists(Path.Combine(_folder, "frames", "frame00000.png")));
        string text = File.ReadAllText(Path0);
        Assert.Matches(@"\r\n0 3 w1 \S+Z [0-9.]+s [0-9a-f]{12}\r\n57 4 w1 ", text); // the file keeps its CRLF lines
        Assert.Contains("frame00057.png is a folder", text);

        CliRun status = CliRunner.Run("control", "status", Path0);
        Assert.Contains("1 finished, 1 failed", status.Output);
        Assert.Contains("frame 57: failed on w1", status.Output);

        // Once the cause is gone, reset --failed returns it and the next worker finishes the film.
        Directory.Delete(Path.Combine(_folder, "frames", "frame00057.png"));
        Assert.Contains("1 frame returned", CliRunner.Run("control", "reset", Path0, "--failed").Output);
        Assert.Equal(0, CliRunner.Run("render", Path0).ExitCode);
        Assert.Contains("2 finished, 0 failed", CliRunner.Run("control", "status", Path0).Output);
    }

    [Fact]
    public void AFrameTooLargeToRenderIsRefusedByStatusAndRenderBeforeAnyClaim()
    {
        File.WriteAllText(Path0, "DefaultPath\nframes\n100000 100000\n25\nLow\n0 1\n");
        byte[] before = File.ReadAllBytes(Path0);
        CliRun status = CliRunner.Run("control", "status", Path0);
        Assert.Equal(2, status.ExitCode);
        Assert.Contains("1 pending", status.Output);
        Assert.Contains("x.control:3: width: width x height must be at most", status.Error);
        CliRun render = CliRunner.Run("render", Path0);
        Assert.Equal(2, render.ExitCode);
        Assert.Contains("x.control:3:", render.Error);
        Assert.Equal(before, File.ReadAllBytes(Path0));
    }

    [Fact]
    public async System.Threading.Tasks.Task StatusAsJsonAndWatchedUntilTheFilmIsDone()
    {
        string stale = DateTime.UtcNow.AddMinutes(-5).ToString("yyyy-MM-dd'T'HH:mm:ss.fff'Z'", System.Globalization.CultureInfo.InvariantCulture);
        File.WriteAllText(Path0, $"DefaultPath\nframes\n16 12\n25\nLow\n0 3\n57 2 pc-1:7 {stale}\n114 4 pc-2:9 2026-12-15T10:00:00.000Z a folder is where the PNG goes\n171 1\n");
        CliRun run = CliRunner.Run("control", "status", Path0, "--json");
        Assert.True(run.ExitCode == 0, run.Error);
        using (var json = System.Text.Json.JsonDocument.Parse(run.Output))
        {
            System.Text.Json.JsonElement root = json.RootElement;
            Assert.Equal(4, root.GetProperty("frames").GetInt32());
            Assert.Equal(1, root.GetProperty("pending").GetInt32());
            Assert.Equal(1, root.GetProperty("stale").GetInt32());
            // Frame 0 is marked finished, but its PNG is not there: broken, not finished.
            Assert.Equal(0, root.GetProperty("finished").GetInt32());
            Assert.Equal(1, root.GetProperty("broken").GetInt32());
            Assert.Equal("not found", root.GetProperty("brokenFrames")[0].GetProperty("problem").GetString());
            Assert.Equal("pc-1:7", root.GetProperty("processingFrames")[0].GetProperty("worker").GetString());
            Assert.True(root.GetProperty("processingFrames")[0].GetProperty("stale").GetBoolean());
            Assert.Equal("a folder is where the PNG goes", root.GetProperty("failedFrames")[0].GetProperty("reason").GetString());
            Assert.Equal(System.Text.Json.JsonValueKind.Null, root.GetProperty("etaSeconds").ValueKind);
        }

        // --watch shows the status again until nothing is pending or processing, then exits.
        // The file changes only once the first status is out (seen through a synchronized writer), however slow the machine.
        var seen = new StringWriter();
        TextWriter shared = TextWriter.Synchronized(seen);
        System.Threading.Tasks.Task<CliRun> watching = System.Threading.Tasks.Task.Run(() =>
        {
            var error = new StringWriter();
            int code = GravirayCli.Run(["control", "status", Path0, "--watch", "0.2"], shared, error);
            return new CliRun(code, seen.ToString(), error.ToString());
        });
        for (int wait = 0; wait < 600 && !watching.IsCompleted; wait++)
        {
            string sofar;
            lock (shared)
            {
                sofar = seen.ToString();
            }

            if (sofar.Contains("1 pending, 1 processing (1 stale)", StringComparison.Ordinal))
            {
                break;
            }

            await System.Threading.Tasks.Task.Delay(50);
        }

        Assert.False(watching.IsCompleted, "--watch ended before the film was done");
        // Replaced by a rename, as workers write it: a watcher never sees it half written.
        File.WriteAllText(Path0 + ".new", File.ReadAllText(Path0).Replace($"57 2 pc-1:7 {stale}", "57 3", StringComparison.Ordinal).Replace("171 1", "171 3", StringComparison.Ordinal));
        File.Move(Path0 + ".new", Path0, overwrite: true);
        Assert.True(await System.Threading.Tasks.Task.WhenAny(watching, System.Threading.Tasks.Task.Delay(TimeSpan.FromSeconds(30))) == watching, "--watch did not end when the film was done");
        CliRun watched = await watching;
        Assert.Equal(0, watched.ExitCode);
        Assert.Contains("1 pending, 1 processing (1 stale)", watched.Output);
        // No worker has work left, so the watch ends; the three frames marked finished have no PNG here, so they are
        // reported broken rather than finished, and the film is not called done.
        Assert.Contains("0 pending, 0 processing (0 stale), 0 finished, 1 failed", watched.Output);
        Assert.Contains("3 frames marked finished have no whole PNG of the film's size", watched.Output);
        Assert.EndsWith("ETA: not done: the broken frames above must be rendered again\n", watched.Output.Replace("\r", string.Empty, StringComparison.Ordinal));
    }

    [Fact]
    public void WatchingAFileThatStaysBadEndsWithItsErrorAndExitCode2()
    {
        File.WriteAllText(Path0, "DefaultPath\nframes\n16 twelve\n25\nLow\n0 1\n");
        CliRun run = CliRunner.Run("control", "status", Path0, "--watch", "0.1");
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("x.control:3:", run.Error);
    }
}
