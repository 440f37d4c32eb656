using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Threading;
using System.Threading.Tasks;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

/// <summary>The lease protocol alone, with a frame callback that renders nothing.</summary>
public sealed class FrameWorkerTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-worker-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void AFrameResetWhileItRendersIsNotMarkedFinishedAfterwards()
    {
        ControlStore store = Store("0 1\n1 1\n");
        var log = new Log();

        // While frame 0 first "renders", someone runs control reset --frames 0: the worker must leave the line alone.
        int renders = 0;
        var processor = new Callback(frame =>
        {
            if (frame == 0 && renders++ == 0)
            {
                store.Update(f => (f.With(0, FrameEntry.Pending), true));
            }
        });
        IReadOnlyList<int> done = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60)), log).Run(processor, CancellationToken.None);

        // It rendered 0, lost it to the reset, then took 0 again and 1: each finished once, under its own claim.
        Assert.Equal(new[] { 1, 0 }.Order(), done.Order());
        Assert.Contains(log.Lines, l => l.Contains("frame 0: rendered, but its line was reset", StringComparison.Ordinal));
        Assert.All(store.Read().Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status));
    }

    [Fact]
    public void AFrameTakenOverByAnotherWorkerIsLeftToIt()
    {
        ControlStore store = Store("0 1\n");
        var processor = new Callback(_ => store.Update(f => (f.With(0, new FrameEntry(FrameStatus.Processing, "other", DateTimeOffset.UtcNow.AddHours(1))), true)));
        IReadOnlyList<int> done = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60)), new Log()).Run(processor, CancellationToken.None);
        Assert.Empty(done);
        Assert.Equal("other", store.Read().Frames[0].Holder);
    }

    [Fact]
    public void APausedWorkerWhoseFrameWasTakenOverAndFinishedNeverPutsItsResultOverTheOthers()
    {
        // The worker "renders" frame 0, pauses past its lease; another worker takes the frame over, writes its PNG and
        // finishes it; then the first resumes and would rename its own PNG over the other's.
        ControlStore store = Store("0 1\n");
        string png = Path.Combine(_folder, "frame0.png");
        bool? committed = null;
        var processor = new ClaimCallback((frame, claim) =>
        {
            File.WriteAllText(png, "the other worker's frame");
            store.Update(f => (f.With(0, FrameEntry.Done("other", DateTimeOffset.UtcNow, TimeSpan.FromSeconds(1))), true));
            committed = claim.CommitWhileHeld(() => File.WriteAllText(png, "the paused worker's frame"));
            if (committed == false)
            {
                throw new FrameClaimLostException("lost");
            }
        });
        var log = new Log();
        IReadOnlyList<int> done = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60)), log).Run(processor, CancellationToken.None);
        Assert.False(committed);
        Assert.Empty(done);
        Assert.Equal("the other worker's frame", File.ReadAllText(png));
        Assert.Equal("other", store.Read().Frames[0].Holder);
        Assert.Contains(log.Lines, l => l.Contains("another worker took it over meanwhile", StringComparison.Ordinal));
    }

    [Fact]
    public void AStaleCopySavedOverTheFileDoesNotMakeAFinishedFrameWaitOutALease()
    {
        // An editor opened the file while frame 0 was claimed, and saves its copy after the worker finished it.
        ControlStore store = Store("0 1\n1 1\n");
        var log = new Log();
        var worker = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromMinutes(5)), log);
        Assert.Equal(0, worker.Claim().Frame);
        string snapshot = File.ReadAllText(store.Path);
        Assert.True(worker.Finish(0, TimeSpan.FromSeconds(1)));
        File.WriteAllText(store.Path, snapshot);

        Assert.Equal(1, worker.Claim().Frame);
        Assert.Equal(FrameStatus.Finished, store.Read().Frames[0].Status);
        Assert.Contains(log.Lines, l => l.Contains("restored to finished", StringComparison.Ordinal));
    }

    [Fact]
    public void WhileTheClaimIsHeldTheResultIsPutInPlaceUnderTheLock()
    {
        ControlStore store = Store("0 1\n");
        bool lockHeld = false;
        var processor = new ClaimCallback((frame, claim) => Assert.True(claim.CommitWhileHeld(() =>
        {
            // A second open of the lock file fails while the commit runs: it runs under the control file's lock.
            try
            {
                using var second = new FileStream(store.Path + ".lock", FileMode.Open, FileAccess.ReadWrite, FileShare.None);
            }
            catch (IOException)
            {
                lockHeld = true;
            }
        })));
        Assert.Equal([0], new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60)), new Log()).Run(processor, CancellationToken.None));
        Assert.True(lockHeld);
    }

    [Fact]
    public async Task TheLeaseStartsWhenTheLockIsTakenNotBeforeTheWait()
    {
        ControlStore store = Store("0 1\n");
        DateTimeOffset released;
        using (var held = new FileStream(store.Path + ".lock", FileMode.OpenOrCreate, FileAccess.ReadWrite, FileShare.None))
        {
            var worker = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(2)), new Log());
            Task<(int? Frame, bool OthersBusy, int Remaining, int Total)> claim = Task.Run(worker.Claim);
            await Task.Delay(2500); // longer than the lease: a lease computed before the wait would already be over
            released = DateTimeOffset.UtcNow;
            held.Dispose();
            Assert.Equal(0, (await claim).Frame);
        }

        DateTimeOffset expiry = store.Read().Frames[0].LeaseExpiry!.Value;
        Assert.True(expiry >= released.AddSeconds(1.9), $"lease expiry {expiry:O} is not 2 s after the lock was free at {released:O}");
    }

    [Theory]
    [InlineData("a=b")]
    [InlineData("two words")]
    [InlineData("")]
    [InlineData("tab\there")]
    public void WorkerNamesThatWouldBreakTheLineAreRefused(string name)
    {
        ControlStore store = Store("0 1\n");
        Assert.Throws<ArgumentException>(() => new FrameWorker(store, new WorkerOptions(name, TimeSpan.FromSeconds(60)), new Log()));
        Assert.Null(WorkerOptions.CheckName(WorkerOptions.DefaultName()));
    }

    [Fact]
    public void AFrameLineWhoseHolderHoldsAnEqualsSignStillReadsAsAFrame()
    {
        // Written by an older build: it must parse, round-trip, and be repairable by control reset.
        string text = "DefaultPath\nframes\n160 120\n25\nLow\nspin=0.5\n0 2 a=b 2026-12-13T06:00:00.000Z\n1 1\n";
        ControlFile file = ControlFile.Parse(text, "c");
        Assert.Equal("a=b", file.Frames[0].Holder);
        Assert.Single(file.Settings);
        Assert.Equal(text, file.Format());
    }

    [Fact]
    public void ResettingManyFramesCopiesTheFileOnce()
    {
        var frames = Enumerable.Range(0, 5).ToDictionary(f => f, _ => new FrameEntry(FrameStatus.Finished));
        ControlFile file = ControlFile.Parse("DefaultPath\nframes\n160 120\n25\nLow\n" + string.Concat(frames.Keys.Select(f => $"{f} 3\n")), "c");
        ControlFile reset = file.WithFrames(frames.Keys.Select(f => new KeyValuePair<int, FrameEntry>(f, FrameEntry.Pending)));
        Assert.All(reset.Frames.Values, e => Assert.Equal(FrameEntry.Pending, e));
        Assert.All(file.Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status)); // the original is unchanged
    }

    [Fact]
    public void AFrameThatCannotBeDoneIsMarkedFailedAndTheOthersGoOn()
    {
        ControlStore store = Store("0 1\n1 1\n2 1\n");
        var processor = new Callback(frame =>
        {
            if (frame == 1)
            {
                throw new FrameFailedException("frames/frame00001.png is a folder;\nname the file");
            }
        });
        var worker = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60)), new Log());
        IReadOnlyList<int> done = worker.Run(processor, CancellationToken.None);

        Assert.Equal(new[] { 0, 2 }, done.Order());
        Assert.Equal(1, worker.FailedCount);
        FrameEntry failed = store.Read().Frames[1];
        Assert.Equal(FrameStatus.Failed, failed.Status);
        Assert.Equal("w", failed.Holder);
        Assert.Equal("frames/frame00001.png is a folder; name the file", failed.Reason); // one line in the file
        Assert.Equal(FrameStatus.Finished, store.Read().Frames[2].Status);
    }

    [Fact]
    public void AFailedLineRoundTripsWithItsReasonAsWritten()
    {
        string text = "DefaultPath\nframes\n160 120\n25\nLow\n0 4 pc-7:12 2026-12-15T10:00:00.123Z it  has  spaces, a=b and 2 3\n1 3\n";
        ControlFile file = ControlFile.Parse(text, "c");
        Assert.Equal(new FrameEntry(FrameStatus.Failed, "pc-7:12", null, new DateTimeOffset(2026, 12, 15, 10, 0, 0, 123, TimeSpan.Zero), "it  has  spaces, a=b and 2 3"), file.Frames[0]);
        Assert.Equal(text, file.Format());

        ControlFile rewritten = file.With(1, FrameEntry.Failure("w", file.Frames[0].At!.Value, "x\r\n0 3"));
        ControlFile again = ControlFile.Parse(rewritten.Format(), "c");
        Assert.Equal(rewritten.Frames, again.Frames);
        Assert.Equal("x 0 3", again.Frames[1].Reason);
    }

    [Fact]
    public void AFinishedLineRecordsItsWorkerTimeAndDurationAndStillReadsAsFinished()
    {
        ControlStore store = Store("0 1\n1 3\n");
        var worker = new FrameWorker(store, new WorkerOptions("pc-7:12", TimeSpan.FromSeconds(60)), new Log());
        Assert.Equal(new[] { 0 }, worker.Run(new Callback(_ => Thread.Sleep(50)), CancellationToken.None));
        string text = File.ReadAllText(store.Path);
        Assert.Matches(@"\n0 3 pc-7:12 \d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z \d+(\.\d+)?s\n1 3\n$", text);
        FrameEntry done = store.Read().Frames[0];
        Assert.Equal(FrameStatus.Finished, done.Status);
        Assert.Equal("pc-7:12", done.Holder);
        Assert.InRange(done.Took!.Value.TotalSeconds, 0.05, 30);

        // A 2015 reader takes the first two fields; ours reads the line back as written.
        Assert.Equal("3", text.Split('\n').First(l => l.StartsWith("0 ", StringComparison.Ordinal)).Split(' ')[1]);
        Assert.Equal(text, ControlFile.Parse(text, "c").Format());
        ControlFile made = ControlFile.Parse(text, "c").With(1, FrameEntry.Done("w", DateTimeOffset.UnixEpoch.AddDays(20000), TimeSpan.FromSeconds(1234.5678)));
        Assert.Equal(made.Frames, ControlFile.Parse(made.Format(), "c").Frames);
        Assert.Contains("\n1 3 w 2024-10-04T00:00:00.000Z 1234.568s\n", made.Format());
    }

    [Fact]
    public void AFrameWhoseRenderThrowsIsRetriedThenMarkedFailedAndTheOthersGoOn()
    {
        ControlStore store = Store("0 1\n1 1\n2 1\n");
        int tries = 0;
        var processor = new Callback(frame =>
        {
            if (frame == 1)
            {
                tries++;
                throw new InvalidOperationException("shading\nbroke");
            }
        });
        var worker = new FrameWorker(store, new WorkerOptions("w", TimeSpan.FromSeconds(60), MaxFailures: 3), new Log());
        Assert.Equal(new[] { 0, 2 }, worker.Run(processor, CancellationToken.None).Order());
        Assert.Equal(3, tries);
        FrameEntry failed = store.Read().Frames[1];
        Assert.Equal(FrameStatus.Failed, failed.Status);
        Assert.Equal("its render threw 3 times, last InvalidOperationException: shading broke", failed.Reason);
    }

    [Fact]
    public void TheCountOfThrownRendersIsKeptInThePendingLineAcrossWorkers()
    {
        ControlStore store = Store("0 1\n");
        var throws = new Callback(_ => throw new InvalidOperationException("once"));

        // One worker that may try once per run, as a scheduler restarting a crashed pod would; its count carries over.
        var first = new FrameWorker(store, new WorkerOptions("a", TimeSpan.FromSeconds(60), MaxFailures: 2, Frames: new HashSet<int> { 0 }), new Log());
        first.Claim();
        first.Retry(0, new InvalidOperationException("first"));
        string text = File.ReadAllText(store.Path);
        Assert.Matches(@"\n0 1 a \S+Z 1x InvalidOperationException: first\n$", text);
        Assert.Equal(text, ControlFile.Parse(text, "c").Format());
        Assert.Equal(1, store.Read().Frames[0].Failures);

        new FrameWorker(store, new WorkerOptions("b", TimeSpan.FromSeconds(60), MaxFailures: 2), new Log()).Run(throws, CancellationToken.None);
        Assert.Equal(FrameStatus.Failed, store.Read().Frames[0].Status);
        Assert.Contains("threw 2 times, last InvalidOperationException: once", store.Read().Frames[0].Reason);
    }

    private ControlStore Store(string frames)
    {
        string path = Path.Combine(_folder, Guid.NewGuid().ToString("N") + ".control");
        File.WriteAllText(path, "DefaultPath\nframes\n160 120\n25\nLow\n" + frames);
        return new ControlStore(path) { LockTimeout = TimeSpan.FromSeconds(20) };
    }

    private sealed class Callback(Action<int> work) : IFrameProcessor
    {
        public string Process(int frame, IFrameClaim claim, CancellationToken cancel)
        {
            work(frame);
            return "ok";
        }
    }

    private sealed class ClaimCallback(Action<int, IFrameClaim> work) : IFrameProcessor
    {
        public string Process(int frame, IFrameClaim claim, CancellationToken cancel)
        {
            work(frame, claim);
            return "ok";
        }
    }

    private sealed class Log : IWorkerLog
    {
        public List<string> Lines { get; } = [];

        public void Claimed(int frame, int remaining, int total) => Lines.Add($"claimed {frame}");

        public void Finished(int frame, string summary) => Lines.Add($"frame {frame}: {summary}");

        public void Info(string message) => Lines.Add(message);
    }

    [Fact]
    public void AFrameWhoseHoldersKeepVanishingIsMarkedFailedNotClaimedForEver()
    {
        // Frame 0 was claimed twice before and its holder vanished each time; the third lapse ends it (--max-failures 3).
        string path = Path.Combine(Path.GetTempPath(), "graviray-vanish-" + Guid.NewGuid().ToString("N") + ".control");
        try
        {
            File.WriteAllText(path, "DefaultPath\nframes\n16 12\n25\nLow\n0 2 ghost 2020-01-01T00:00:00.000Z 2x\n1 2 ghost 2020-01-01T00:00:00.000Z\n2 1\n");
            var worker = new FrameWorker(new ControlStore(path), new WorkerOptions("w", TimeSpan.FromMinutes(1), MaxFailures: 3), new Log());
            Assert.Equal(1, worker.Claim().Frame); // frame 0 is given up, frame 1 taken over
            ControlFile file = ControlFile.Parse(File.ReadAllText(path), path);
            Assert.Equal(FrameStatus.Failed, file.Frames[0].Status);
            Assert.Contains("claimed 3 times and never finished", file.Frames[0].Reason, StringComparison.Ordinal);
            Assert.Contains("the last, ghost", file.Frames[0].Reason, StringComparison.Ordinal);

            // Frame 1's takeover is its first try that did not finish: the count rides on the claim, and reads back.
            Assert.Equal(1, file.Frames[1].Failures);
            Assert.Matches(@"\n1 2 w \S+Z 1x\n", File.ReadAllText(path));
            Assert.Equal(FrameStatus.Pending, file.Frames[2].Status);
        }
        finally
        {
            File.Delete(path);
            File.Delete(path + ".lock");
        }
    }

}
