using System;
using System.Collections.Generic;
using System.IO;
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

}
