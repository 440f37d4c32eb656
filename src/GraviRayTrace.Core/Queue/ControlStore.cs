using System;
using System.Diagnostics;
using System.IO;
using System.Threading;
using GraviRayTrace.IO;

namespace GraviRayTrace.Queue;

/// <summary>The control file's lock could not be taken in time.</summary>
public sealed class ControlLockTimeoutException : Exception
{
    /// <summary>Creates the exception.</summary>
    public ControlLockTimeoutException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public ControlLockTimeoutException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public ControlLockTimeoutException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}

/// <summary>
/// Reads and changes a control file shared by many machines.
/// </summary>
/// <remarks>
/// <para>Mutual exclusion: a sidecar lock file <c>CONTROL.lock</c>, opened with FileShare.None and never replaced or
/// deleted. On Linux .NET maps FileShare.None to an advisory flock, which NFS turns into a byte-range lock other
/// clients see, and which CIFS (kernel 5.5+) turns into a mandatory byte-range lock that makes every other I/O on
/// that file fail; on Windows it is a share-mode lock at open. Locking a sidecar file and never the control file
/// itself keeps all of these working: readers of the control file are never blocked or failed.</para>
/// <para>Updates: under the lock, the control file is read, changed, written to a temporary file in the same folder,
/// flushed and renamed over it (<see cref="AtomicFile"/>), so a reader sees the old file or the new one, never half,
/// and a worker killed at any point leaves a file that parses.</para>
/// <para>Shares where flock does not exclude: the first time a store takes its lock it opens the lock file a second
/// time; if that open succeeds, flock is not excluding (NFS mounted <c>nolock</c>, some FUSE and SMB mounts, or
/// DOTNET_SYSTEM_IO_DISABLEFILELOCKING), so the store warns, leaves the marker <c>CONTROL.lock.fallback</c> and from
/// then on takes an <see cref="OwnerFileLock"/> as well. Every store takes the owner-file lock too while that marker
/// exists, so a farm whose clients differ (one mounts with locks, one without) still excludes.</para>
/// <para>Retries: an exponential backoff from 10 ms doubling to 1 s with ±50 % jitter (the 2015 program retried
/// every second), until <see cref="LockTimeout"/>.</para>
/// </remarks>
public sealed class ControlStore
{
    private readonly string _lockPath;
    private bool? _flockExcludes;

    /// <summary>Creates a store for a control file.</summary>
    /// <param name="path">The control file.</param>
    public ControlStore(string path)
    {
        Path = System.IO.Path.GetFullPath(path);
        _lockPath = Path + ".lock";
    }

    /// <summary>Gets the control file's full path.</summary>
    public string Path { get; }

    /// <summary>Gets the folder relative output paths start from.</summary>
    public string Folder => System.IO.Path.GetDirectoryName(Path)!;

    /// <summary>Gets or sets a test's fault hook (default: none).</summary>
    public IFaultHook Faults { get; set; } = NoFaults.Instance;

    /// <summary>Gets or sets how long to try for the lock before giving up.</summary>
    public TimeSpan LockTimeout { get; set; } = TimeSpan.FromSeconds(60);

    /// <summary>Gets or sets a value indicating whether to take the owner-file lock always, not only where flock fails.</summary>
    public bool AlwaysOwnerFile { get; set; }

    /// <summary>Gets or sets who takes the lock, as written in an owner file.</summary>
    public string Holder { get; set; } = Environment.MachineName + "~" + Environment.ProcessId.ToString(System.Globalization.CultureInfo.InvariantCulture);

    /// <summary>Gets or sets where warnings go (that the share's locks do not exclude).</summary>
    public Action<string> Warning { get; set; } = _ => { };

    /// <summary>Gets the marker that tells every worker to take the owner-file lock as well.</summary>
    public string FallbackMarkerPath => Path + ".lock.fallback";

    /// <summary>Gets the owner file of the lock that needs no flock.</summary>
    public string OwnerPath => Path + ".lock.owner";

    /// <summary>
    /// Reads the control file (no lock needed: it is only ever replaced whole). It is opened sharing read, write and
    /// delete, so a reader never stands in the way of a worker replacing the file.
    /// </summary>
    /// <returns>The parsed file.</returns>
    public ControlFile Read()
    {
        // A file being saved in place by an editor or a script may be read half-written and not parse: it is read
        // again once it has stood still for a moment; only what stays wrong is the error it is.
        for (int attempt = 0; ; attempt++)
        {
            Stamp before = StampOf(Path);
            try
            {
                return ReadAsItStands();
            }
            catch (ControlFileException e) when (attempt < 10 && e.InnerException is null)
            {
                Faults.Reached("settling");
                if (StampOf(Path) == before && Settled(before))
                {
                    throw; // it stood still: it is as bad as it reads
                }

                // It changed while it was read or just after: a save in progress. Read it again.
            }
        }
    }

    private ControlFile ReadAsItStands()
    {
        // Windows' ReplaceFile (and Wine's) moves the old file away before the new one takes its name, and a file
        // being replaced may refuse an open for a moment: a reader without the lock retries for about half a second
        // before it calls the file missing or unreadable.
        for (int attempt = 0; ; attempt++)
        {
            try
            {
                return ControlFile.Parse(ReadBounded(Path), Path);
            }
            catch (Exception e) when (attempt < 5 && e is FileNotFoundException or UnauthorizedAccessException or FileProblemException { Missing: true })
            {
                Thread.Sleep(20 << attempt);
            }
            catch (FileProblemException e) when (e.Missing)
            {
                throw new ControlFileException($"{Path}: control file not found", e);
            }
            catch (FileNotFoundException e)
            {
                throw new ControlFileException($"{Path}: control file not found", e);
            }
            catch (FileProblemException e)
            {
                throw new ControlFileException($"{Path}: {e.Problem}: not a control file", e);
            }
        }
    }

    /// <summary>The most a control file may hold: 64 MiB, some 1.5 million frame lines.</summary>
    public const int MaxBytes = 64 << 20;

    /// <summary>
    /// Reads at most <see cref="MaxBytes"/> of a regular file (a control file that is a FIFO must not hang a worker,
    /// one linked to /dev/zero must not take all memory).
    /// </summary>
    private static string ReadBounded(string path)
    {
        byte[] bytes = FileKinds.ReadBounded(path, MaxBytes);

        // UTF-16 (PowerShell 5.1's >) would read as header lines full of NULs: refused whole, before any line counts.
        if (TextFiles.Utf16Problem(bytes) is string utf16)
        {
            throw new ControlFileException($"{path}: {utf16}");
        }

        // Decoded without stripping a byte-order mark: it stays U+FEFF, which the parser notes and a rewrite keeps. Bytes
        // that are not UTF-8 (a Windows-1252 comment) are kept as they are too, not turned into U+FFFD by a rewrite.
        return TextFiles.DecodeKeepingBytes(bytes);
    }

    /// <summary>
    /// Changes the control file under the lock. <paramref name="change"/> gets the current file and returns the new
    /// one, or null to leave it untouched; the result of the change is returned.
    /// </summary>
    /// <typeparam name="T">What the change reports.</typeparam>
    /// <param name="change">The change.</param>
    /// <returns>What the change reported.</returns>
    public T Update<T>(Func<ControlFile, (ControlFile? NewFile, T Result)> change)
    {
        ArgumentNullException.ThrowIfNull(change);
        int redone = 0;
        while (true)
        {
            using Held lockHandle = AcquireLock();
            Faults.Reached("locked");
            (ControlFile current, Stamp read) = ReadWhole();
            Faults.Reached("read");
            (ControlFile? next, T result) = change(current);
            if (next is not null)
            {
                // Editors and scripts do not take the lock: a file saved while this update was made (sed -i, an editor
                // renaming its copy in, a save in place) would be lost under the rename. Read again and redo instead.
                if (StampOf(Path) != read)
                {
                    if (++redone > 20)
                    {
                        throw new ControlFileException($"{Path}: another program keeps saving it while workers update it; stop it (an editor with auto-save, a sync tool) and start the worker again");
                    }

                    Warning($"{Path} was saved by another program while this worker updated it; reading it again");
                    Thread.Sleep(50 * redone);
                    continue;
                }

                // The lock file may have been deleted (a clean-up job, an output written over it) while it was held:
                // then another worker may hold a lock on a new file at the path, and writing now would lose its
                // update. Taken again from the start instead.
                if (!lockHandle.IsAtPath(_lockPath))
                {
                    Warning($"{_lockPath} was deleted or replaced while this worker held it; taking the lock again");
                    continue;
                }

                // Checked again at the rename itself: the temporary file's write and flush take milliseconds, in which
                // an editor can open the file and start saving into it.
                try
                {
                    AtomicFile.WriteBytes(Path, TextFiles.EncodeKeepingBytes(next.Format()), Faults, rename =>
                    {
                        if (StampOf(Path) != read)
                        {
                            return false;
                        }

                        rename();
                        return true;
                    });
                }
                catch (CommitRefusedException) when (redone < 20)
                {
                    redone++;
                    Warning($"{Path} was saved by another program while this worker updated it; reading it again");
                    continue;
                }

                Faults.Reached("written");
            }

            return result;
        }
    }

    /// <summary>Writes a new control file (for <c>control init</c>); fails if one exists.</summary>
    /// <param name="file">The content.</param>
    public void Create(ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(file);
        using IDisposable lockHandle = AcquireLock();
        if (File.Exists(Path))
        {
            throw new IOException($"{Path} exists already");
        }

        AtomicFile.WriteBytes(Path, TextFiles.EncodeKeepingBytes(file.Format()), Faults);
    }

    private Held AcquireLock()
    {
        // A lock file planted as a symbolic link would make every worker create or open whatever it points at.
        if (new FileInfo(_lockPath).LinkTarget is not null)
        {
            throw new ControlFileException($"{_lockPath}: the lock file is a symbolic link; remove it (workers create the lock file themselves)");
        }

        var watch = Stopwatch.StartNew();
        TimeSpan delay = TimeSpan.FromMilliseconds(10);
        FileStream? flock = null;
        while (true)
        {
            try
            {
                flock ??= new FileStream(_lockPath, FileMode.OpenOrCreate, FileAccess.ReadWrite, FileShare.None);

                // The file locked must still be the file at the path: one deleted between the open and the lock (or
                // replaced, by an output written over it) locks nothing other workers see. Opened again then. (Windows
                // refuses to delete a file open without FileShare.Delete, and refuses this process a second open.)
                if (!OperatingSystem.IsWindows() && FileKinds.IdOf(flock.SafeFileHandle) is FileId held && FileKinds.IdOf(_lockPath) != held
                    && watch.Elapsed < LockTimeout)
                {
                    flock.Dispose();
                    flock = null;
                    continue;
                }
            }
            catch (IOException e) when (!IsHeldByAnother(e))
            {
                // Not another worker's lock: a read-only share (EROFS), a full disk, a vanished folder. Waiting would
                // only blame "another process" a minute later.
                throw new IOException($"cannot open the lock file {_lockPath}: {e.Message}", e);
            }
            catch (IOException) when (watch.Elapsed < LockTimeout)
            {
                Backoff(ref delay);
                continue;
            }
            catch (IOException e)
            {
                throw new ControlLockTimeoutException(
                    $"could not lock {Path} within {LockTimeout.TotalSeconds:F0} s: {_lockPath} is held by another process (a worker stuck holding it? the lock is the file's open handle, so it is released when that process ends)", e);
            }

            try
            {
                if (!NeedsOwnerFile())
                {
                    return new Held(flock, null);
                }

                if (OwnerFileLock.TryTake(OwnerPath, Holder) is OwnerFileLock owner)
                {
                    return new Held(flock, owner);
                }

                if (watch.Elapsed >= LockTimeout)
                {
                    throw new ControlLockTimeoutException(
                        $"could not lock {Path} within {LockTimeout.TotalSeconds:F0} s: {OwnerPath} is held (its holder and expiry are in it; it is taken over {OwnerFileLock.Hold.TotalSeconds:F0} s after it was taken)");
                }
            }
            catch
            {
                // Whatever failed, the flock is not left held until a finalizer runs.
                flock.Dispose();
                throw;
            }

            Backoff(ref delay);
        }
    }

    /// <summary>
    /// Whether an open may have failed because another process holds the file: anything but the errors that say the
    /// file cannot be opened at all, whoever holds it (a read-only file system, a full disk or quota, a missing folder;
    /// on Unix the exception's HResult is the errno), which no waiting mends.
    /// </summary>
    private static bool IsHeldByAnother(IOException e) =>
        e is not DirectoryNotFoundException
        && !(!OperatingSystem.IsWindows() && e.HResult is 30 /* EROFS */ or 28 /* ENOSPC */ or 122 /* EDQUOT, Linux */ or 69 /* EDQUOT, macOS */)
        && !(OperatingSystem.IsWindows() && (e.HResult & 0xFFFF) is 19 /* write-protected */ or 112 /* disk full */ or 3 /* path not found */);

    /// <summary>Held by another worker: back off with jitter so that workers do not retry in step.</summary>
    private void Backoff(ref TimeSpan delay)
    {
        double jitter = 0.5 + Random.Shared.NextDouble();
        Thread.Sleep(TimeSpan.FromMilliseconds(Math.Min(delay.TotalMilliseconds * jitter, LockTimeout.TotalMilliseconds)));
        delay = TimeSpan.FromMilliseconds(Math.Min(delay.TotalMilliseconds * 2, 1000));
    }

    /// <summary>
    /// Whether the owner-file lock is needed besides the flock: when asked to, when the flock was found not to exclude
    /// (tested once, while it is held), or when another worker of the farm found so (its marker exists).
    /// </summary>
    private bool NeedsOwnerFile()
    {
        if (_flockExcludes is null)
        {
            _flockExcludes = FlockExcludes();
            if (_flockExcludes == false)
            {
                Warning($"the lock on {_lockPath} does not exclude other processes (a share mounted without locks, or DOTNET_SYSTEM_IO_DISABLEFILELOCKING): taking {OwnerPath} as well, and leaving {FallbackMarkerPath} so that every worker does");
                try
                {
                    IO.AtomicFile.WriteAllText(FallbackMarkerPath, "A worker found that flock does not exclude on this share, so every worker also takes CONTROL.lock.owner.\nRemove this file once every client mounts the share with working locks.\n");
                }
                catch (Exception e) when (e is IOException or UnauthorizedAccessException)
                {
                    Warning($"could not write {FallbackMarkerPath}: {e.Message}");
                }
            }
        }

        return AlwaysOwnerFile || _flockExcludes == false || File.Exists(FallbackMarkerPath);
    }

    /// <summary>While the lock file is held with FileShare.None, a second open of it must fail; if it opens, flock did not exclude.</summary>
    private bool FlockExcludes()
    {
        try
        {
            using var second = new FileStream(_lockPath, FileMode.Open, FileAccess.ReadWrite, FileShare.None);
            return false;
        }
        catch (IOException)
        {
            return true;
        }
        catch (UnauthorizedAccessException)
        {
            return true; // refused outright: nobody else gets it either
        }
    }

    /// <summary>
    /// Reads the file under the lock as a whole version of it. Workers replace it by rename, but an editor, a script or
    /// a copy may save it in place (truncate, write part, pause, write the rest), and a read in between can parse: cut
    /// after a frame line it reads as a shorter film, which written back would lose the rest for good. So a read that
    /// is cut inside a line or has fewer frame lines than this store last read (one that does not parse is waited out
    /// by <see cref="Read"/>) is taken only once the file has stood still for a moment; within a few seconds a save in progress ends and the whole
    /// file is read. A file that stays so (frames removed by hand, a last line without its line end) is then taken as
    /// it stands, and one that stays unreadable is the error it is.
    /// </summary>
    private (ControlFile File, Stamp Stamp) ReadWhole()
    {
        var watch = Stopwatch.StartNew();
        while (true)
        {
            // Read itself waits out a save that leaves the file unparsable; what is left is a file that parses but
            // is suspicious.
            Stamp before = StampOf(Path);
            ControlFile file = Read();
            string? problem = file.EndsInsideALine ? "cut inside a line"
                : _lastFrameCount is int last && file.Frames.Count < last ? "with fewer frame lines than before"
                : null;
            if (problem is not null)
            {
                Faults.Reached("settling");
            }

            // A version already taken as it stands (a last line without its line end, say) is not waited for again.
            if (problem is null || before == _takenAsItStands || watch.Elapsed >= s_settleTimeout || (StampOf(Path) == before && Settled(before)))
            {
                _lastFrameCount = file.Frames.Count;
                _takenAsItStands = problem is null ? null : before;
                return (file, before);
            }

            Thread.Sleep(s_settleStep);
        }
    }

    /// <summary>Whether the file has not been written for 300 ms (by this machine's clock and the file's).</summary>
    private bool Settled(Stamp stamp)
    {
        Thread.Sleep(s_settleTime);
        return StampOf(Path) == stamp;
    }

    /// <summary>How long a suspicious read waits for the file to stand still.</summary>
    private static readonly TimeSpan s_settleTime = TimeSpan.FromMilliseconds(300);

    private static readonly TimeSpan s_settleStep = TimeSpan.FromMilliseconds(50);

    /// <summary>How long a read waits at most for a save in progress to end.</summary>
    private static readonly TimeSpan s_settleTimeout = TimeSpan.FromSeconds(5);

    private int? _lastFrameCount;

    private Stamp? _takenAsItStands;

    /// <summary>What tells one version of the file from another without reading it: identity, size and time of writing.</summary>
    private readonly record struct Stamp(FileId? Id, long Length, long WriteTicks);

    private static Stamp StampOf(string path)
    {
        var info = new FileInfo(path);
        return info.Exists ? new Stamp(FileKinds.IdOf(path), info.Length, info.LastWriteTimeUtc.Ticks) : new Stamp(null, -1, 0);
    }

    /// <summary>The flock handle and, where needed, the owner-file lock; released in reverse order.</summary>
    private sealed class Held(FileStream flock, OwnerFileLock? owner) : IDisposable
    {
        /// <summary>Whether the locked file is still the one at the path (unknown identities count as yes).</summary>
        public bool IsAtPath(string path) =>
            OperatingSystem.IsWindows() || FileKinds.IdOf(flock.SafeFileHandle) is not FileId held || FileKinds.IdOf(path) == held;

        public void Dispose()
        {
            owner?.Dispose();
            flock.Dispose();
        }
    }
}
