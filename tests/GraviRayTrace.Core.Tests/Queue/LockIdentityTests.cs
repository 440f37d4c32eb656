using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

/// <summary>The lock file deleted while a worker holds it: the worker notices and takes the lock again before it writes.</summary>
public sealed class LockIdentityTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-lockid-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    /// <summary>Deletes the lock file the first time the store has read the control file under it.</summary>
    private sealed class DeleteLockOnce(string lockPath) : IFaultHook
    {
        public List<string> Points { get; } = [];

        public void Reached(string point)
        {
            Points.Add(point);
            if (point == "read" && Points.FindAll(p => p == "read").Count == 1)
            {
                File.Delete(lockPath); // as a clean-up job, or an output written over it, would
            }
        }

        public void BeforeWrite(string path)
        {
        }

        public void BeforeRead(string path)
        {
        }
    }

    [Fact]
    public void AnUpdateWhoseLockFileWasDeletedTakesTheLockAgainBeforeItWrites()
    {
        Assert.False(OperatingSystem.IsWindows(), "Windows refuses to delete a file held open without FileShare.Delete");
        string path = Path.Combine(_folder, "c.control");
        File.WriteAllText(path, "DefaultPath\nframes\n8 6\n25\nLow\n0 1\n1 1\n");
        var faults = new DeleteLockOnce(path + ".lock");
        var warnings = new List<string>();
        var store = new ControlStore(path) { Faults = faults, Warning = warnings.Add };

        int written = store.Update(file => (file.With(0, FrameEntry.Pending with { Status = FrameStatus.Finished }), 1));

        Assert.Equal(1, written);
        Assert.Equal(["locked", "read", "locked", "read", "temp-written", "written"], faults.Points);
        Assert.Contains(warnings, w => w.Contains("was deleted or replaced while this worker held it", StringComparison.Ordinal));
        Assert.True(File.Exists(path + ".lock"));
        Assert.Equal(FrameStatus.Finished, store.Read().Frames[0].Status);
    }

    /// <summary>Saves the control file as an editor or sed -i does (a new file renamed in) the first time it is read.</summary>
    private sealed class EditOnce(string path) : IFaultHook
    {
        private bool _done;

        public void Reached(string point)
        {
            if (point == "read" && !_done)
            {
                _done = true;
                File.WriteAllText(path + ".edit", File.ReadAllText(path).Replace("spin=0.5", "spin=0.7", StringComparison.Ordinal));
                File.Move(path + ".edit", path, overwrite: true);
            }
        }

        public void BeforeWrite(string path)
        {
        }

        public void BeforeRead(string path)
        {
        }
    }

    [Fact]
    public void AnEditSavedWhileAWorkerUpdatesTheFileIsReadAgainNotLost()
    {
        string path = Path.Combine(_folder, "e.control");
        File.WriteAllText(path, "DefaultPath\nframes\n8 6\n25\nLow\nspin=0.5\n0 1\n1 1\n");
        var warnings = new List<string>();
        var store = new ControlStore(path) { Faults = new EditOnce(path), Warning = warnings.Add };
        store.Update(file => (file.With(1, FrameEntry.Pending with { Status = FrameStatus.Finished }), 0));
        string text = File.ReadAllText(path);
        Assert.Contains("spin=0.7\n", text, StringComparison.Ordinal); // the edit is kept
        Assert.Contains("\n1 3\n", text, StringComparison.Ordinal); // and the update made on top of it
        Assert.Contains(warnings, w => w.Contains("was saved by another program", StringComparison.Ordinal));
    }


    /// <summary>Signals when the store reaches a step.</summary>
    private sealed class SignalAt(string step) : IFaultHook
    {
        public System.Threading.ManualResetEventSlim Reached { get; } = new();

        void IFaultHook.Reached(string point)
        {
            if (point == step)
            {
                Reached.Set();
            }
        }

        public void BeforeWrite(string path)
        {
        }

        public void BeforeRead(string path)
        {
        }
    }

    [Theory]
    [InlineData("after a frame line")]
    [InlineData("inside a frame line")]
    public void ASaveInPlaceThatIsReadHalfWayIsWaitedForNotTakenAsAShorterFilm(string cut)
    {
        // As Notepad, cp or a script saves: truncate, write part, pause, write the rest, into the same file.
        string path = Path.Combine(_folder, "n.control");
        string whole = "DefaultPath\nframes\n8 6\n25\nLow\n" + string.Concat(System.Linq.Enumerable.Range(0, 10).Select(f => $"{f} 1\n"));
        File.WriteAllText(path, whole);
        var settling = new SignalAt("settling");
        var store = new ControlStore(path) { Faults = settling };
        store.Update(file => (file.With(9, FrameEntry.Pending with { Status = FrameStatus.Finished }), 0)); // it has seen ten frames
        string saved = File.ReadAllText(path).Replace("\n3 1\n", "\n3 1\n# saved by hand\n", StringComparison.Ordinal);
        int half = cut == "after a frame line" ? saved.IndexOf("5 1\n", StringComparison.Ordinal) : saved.IndexOf("5 1\n", StringComparison.Ordinal) + 1;

        Exception? failed = null;
        using (var stream = new FileStream(path, FileMode.Open, FileAccess.Write, FileShare.ReadWrite | FileShare.Delete))
        {
            stream.SetLength(0);
            stream.Write(System.Text.Encoding.UTF8.GetBytes(saved[..half]));
            stream.Flush(flushToDisk: true);

            // A thread of its own: a busy thread pool must not delay the update past the rest of the save.
            var update = new System.Threading.Thread(() =>
            {
                try
                {
                    store.Update(file => (file.With(0, new FrameEntry(FrameStatus.Processing, "w", DateTimeOffset.UtcNow.AddMinutes(5))), 0));
                }
                catch (Exception e)
                {
                    failed = e;
                }
            });
            update.Start();
            Assert.True(settling.Reached.Wait(TimeSpan.FromSeconds(30)), "the update never read the half-saved file");
            stream.Write(System.Text.Encoding.UTF8.GetBytes(saved[half..]));
            stream.Flush(flushToDisk: true);
            stream.Dispose();
            Assert.True(update.Join(TimeSpan.FromSeconds(30)));
        }

        Assert.Null(failed);
        ControlFile after = store.Read();
        Assert.Equal(10, after.Frames.Count); // no frame line lost
        Assert.Equal(FrameStatus.Processing, after.Frames[0].Status); // the update made on the whole file
        Assert.Equal(FrameStatus.Finished, after.Frames[9].Status);
        Assert.Contains("# saved by hand", File.ReadAllText(path), StringComparison.Ordinal);
    }

}
