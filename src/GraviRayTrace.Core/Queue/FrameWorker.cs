using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Threading;

namespace GraviRayTrace.Queue;

/// <summary>How a worker behaves.</summary>
/// <param name="Name">Its name in processing lines (no spaces), for example host:pid.</param>
/// <param name="Lease">How long a claim lasts without renewal; it is renewed every third of it while the frame is processed.</param>
/// <param name="Wait">Keep polling while frames are processing elsewhere (their leases may lapse).</param>
/// <param name="Frames">Only these frames (scheduler mode), or null for all.</param>
/// <param name="Poll">How often to look again with <paramref name="Wait"/>.</param>
/// <param name="MaxFailures">How many times a frame's render may throw before the frame is marked failed.</param>
public sealed record WorkerOptions(string Name, TimeSpan Lease, bool Wait = false, IReadOnlySet<int>? Frames = null, TimeSpan? Poll = null, int MaxFailures = WorkerOptions.DefaultMaxFailures)
{
    /// <summary>The default of <see cref="MaxFailures"/>.</summary>
    public const int DefaultMaxFailures = 3;

    /// <summary>The longest name a worker may have.</summary>
    public const int MaxNameLength = 64;

    /// <summary>The shortest lease.</summary>
    public static readonly TimeSpan MinLease = TimeSpan.FromSeconds(1);

    /// <summary>The longest lease: a day (renewed every third of it, and a timer's period must stay representable).</summary>
    public static readonly TimeSpan MaxLease = TimeSpan.FromDays(1);

    /// <summary>Gets the default lease.</summary>
    public static TimeSpan DefaultLease => TimeSpan.FromMinutes(5);

    /// <summary>A worker name from the machine and process: host:pid, with any character a name may not hold made '_'.</summary>
    /// <returns>The name.</returns>
    public static string DefaultName()
    {
        string host = new(Environment.MachineName.Select(c => IsNameChar(c) ? c : '_').Take(MaxNameLength - 12).ToArray());
        return string.Create(CultureInfo.InvariantCulture, $"{(host.Length > 0 ? host : "host")}:{Environment.ProcessId}");
    }

    /// <summary>
    /// The one rule for worker names: 1 to 64 of A-Z, a-z, 0-9 and . _ : @ + -. A name is a field of a frame line, so
    /// it may hold no space, '=' (which would make the line a setting) or anything else the line format gives meaning.
    /// </summary>
    /// <param name="name">The name.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckName(string name) =>
        name is { Length: > 0 and <= MaxNameLength } && name.All(IsNameChar)
            ? null
            : $"a worker name is 1 to {MaxNameLength} of the characters A-Z a-z 0-9 . _ : @ + -, not '{name}'";

    /// <summary>The one rule for leases.</summary>
    /// <param name="seconds">The lease in seconds.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckLease(double seconds) =>
        double.IsFinite(seconds) && seconds >= MinLease.TotalSeconds && seconds <= MaxLease.TotalSeconds
            ? null
            : FormattableString.Invariant($"a lease is {MinLease.TotalSeconds} to {MaxLease.TotalSeconds} seconds");

    private static bool IsNameChar(char c) => char.IsAsciiLetterOrDigit(c) || c is '.' or '_' or ':' or '@' or '+' or '-';
}

/// <summary>What a worker tells its host (the console, a test).</summary>
public interface IWorkerLog
{
    /// <summary>A frame was claimed.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="remaining">Frames pending or processing (including this one).</param>
    /// <param name="total">Frames this worker may take.</param>
    void Claimed(int frame, int remaining, int total);

    /// <summary>A frame was finished.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="summary">What its processing reported.</param>
    void Finished(int frame, string summary);

    /// <summary>Anything else worth a line.</summary>
    /// <param name="message">The message.</param>
    void Info(string message);
}

/// <summary>
/// Thrown by a <see cref="IFrameProcessor"/> when this frame cannot be done as the files stand (its output path is a
/// folder, say): the worker marks it failed with the reason and goes on with the other frames.
/// </summary>
public sealed class FrameFailedException : Exception
{
    /// <summary>Creates the exception.</summary>
    public FrameFailedException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">Why the frame failed: one line, kept in the control file.</param>
    public FrameFailedException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">Why the frame failed.</param>
    /// <param name="innerException">The cause.</param>
    public FrameFailedException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}

/// <summary>The claim a processor puts its result in place under.</summary>
public interface IFrameClaim
{
    /// <summary>
    /// Runs <paramref name="commit"/> (the rename that puts the result in place) under the control file's lock, and
    /// only while the frame is still this worker's claim: a worker paused past its lease, whose frame another worker
    /// took over and finished, must not rename its own result over that one.
    /// </summary>
    /// <param name="commit">Puts the result in place.</param>
    /// <returns>False when the claim was lost (commit was not run).</returns>
    bool CommitWhileHeld(Action commit);
}

/// <summary>A processor's result was not put in place because the frame's claim was lost meanwhile.</summary>
public sealed class FrameClaimLostException : Exception
{
    /// <summary>Creates the exception.</summary>
    public FrameClaimLostException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public FrameClaimLostException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public FrameClaimLostException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}

/// <summary>Does the work of one claimed frame; the queue knows nothing of what that is.</summary>
public interface IFrameProcessor
{
    /// <summary>
    /// Processes a claimed frame, leaving its result in place before returning (the frame is marked finished only
    /// after), through <see cref="IFrameClaim.CommitWhileHeld"/>. Throws <see cref="FrameFailedException"/> when the
    /// frame cannot be done, to mark it failed and go on; <see cref="FrameClaimLostException"/> when the claim was lost
    /// before the result was put in place; anything else hands the frame back; OperationCanceledException when
    /// cancelled.
    /// </summary>
    /// <param name="frame">The frame.</param>
    /// <param name="claim">The claim to put the result in place under.</param>
    /// <param name="cancel">Cancels the work.</param>
    /// <returns>A one-line summary for the log.</returns>
    string Process(int frame, IFrameClaim claim, CancellationToken cancel);

    /// <summary>
    /// Sees the control file as it stands, under its lock, before each claim: a processor whose work depends on the
    /// file's settings takes up a sanctioned change here, or throws <see cref="ControlFileException"/> to stop the
    /// worker before it claims anything with settings that no longer hold.
    /// </summary>
    /// <param name="file">The file.</param>
    /// <returns>A line for the log, or null.</returns>
    string? Prepare(ControlFile file) => null;

    /// <summary>Gets what the frames are being made with (a settings fingerprint), written on each finished line.</summary>
    string? Version => null;
}

/// <summary>
/// One worker of the frame queue, as a lease protocol: <see cref="Claim()"/> a pending frame (or one whose lease
/// lapsed), <see cref="Renew"/> the lease every third of it while a <see cref="IFrameProcessor"/> works on it,
/// then <see cref="Finish"/> it, or <see cref="Release"/> it when the work failed or was cancelled.
/// </summary>
/// <remarks>
/// Invariant: this worker changes a frame's line only while the line is its own claim, the holder and lease expiry
/// it last wrote (<see cref="Claim()"/> and <see cref="Renew"/> remember the expiry). A frame reset or taken over by
/// another worker meanwhile is left as it is. Every lease is computed after the lock is taken, so time spent
/// waiting for the lock never shortens it, and is stored to the millisecond the file keeps.
/// </remarks>
public sealed class FrameWorker
{
    private readonly Dictionary<int, DateTimeOffset> _held = [];
    private readonly Dictionary<int, int> _failures = [];

    /// <summary>The finished lines this worker wrote: what a stale copy of the file saved over it is restored to.</summary>
    private readonly Dictionary<int, FrameEntry> _finished = [];
    private readonly ControlStore _store;
    private readonly WorkerOptions _options;
    private readonly IWorkerLog _log;

    /// <summary>Creates a worker.</summary>
    /// <param name="store">The control file.</param>
    /// <param name="options">Behaviour.</param>
    /// <param name="log">Where to report.</param>
    public FrameWorker(ControlStore store, WorkerOptions options, IWorkerLog log)
    {
        _store = store ?? throw new ArgumentNullException(nameof(store));
        _options = options ?? throw new ArgumentNullException(nameof(options));
        _log = log ?? throw new ArgumentNullException(nameof(log));
        if ((WorkerOptions.CheckName(_options.Name) ?? WorkerOptions.CheckLease(_options.Lease.TotalSeconds)
            ?? (_options.MaxFailures is >= 1 and <= 100 ? null : "max failures must be from 1 to 100")) is string problem)
        {
            throw new ArgumentException(problem, nameof(options));
        }
    }

    /// <summary>Processes frames until none is left (or, with Wait, none is pending or processing).</summary>
    /// <param name="processor">Does each claimed frame's work.</param>
    /// <param name="cancel">Stops the worker; its frame is handed back.</param>
    /// <returns>The frames this worker finished.</returns>
    public IReadOnlyList<int> Run(IFrameProcessor processor, CancellationToken cancel)
    {
        ArgumentNullException.ThrowIfNull(processor);
        var done = new List<int>();
        while (!cancel.IsCancellationRequested)
        {
            (int? frame, bool othersBusy, int remaining, int total) = Claim(processor);
            int failed = FailedCount;
            if (frame is not int n)
            {
                if (othersBusy && _options.Wait)
                {
                    _log.Info("nothing to claim; waiting for frames other workers hold");
                    // A quarter lease, but at most 5 s: a worker waiting at the film's end notices others finishing
                    // soon, while the lock it takes to look stays mostly free for them.
                    cancel.WaitHandle.WaitOne(_options.Poll ?? TimeSpan.FromSeconds(Math.Clamp(_options.Lease.TotalSeconds / 4, 1, 5)));
                    continue;
                }

                _log.Info(othersBusy ? "nothing to claim; other workers are finishing the rest"
                    : failed > 0 ? string.Create(CultureInfo.InvariantCulture, $"every frame is finished but {failed} failed (see control status; control reset --failed returns them)")
                    : "every frame is finished");
                break;
            }

            _log.Claimed(n, remaining, total);
            _store.Faults.Reached("claimed");
            string summary;
            var took = System.Diagnostics.Stopwatch.StartNew();
            try
            {
                using var renewal = new Timer(_ => Renew(n), null, _options.Lease / 3, _options.Lease / 3);
                summary = processor.Process(n, new Claimed(this, n), cancel);
                renewal.Change(Timeout.Infinite, Timeout.Infinite);
            }
            catch (FrameFailedException e)
            {
                Fail(n, e.Message);
                continue;
            }
            catch (FrameClaimLostException)
            {
                Forget(n);
                _log.Info(string.Create(CultureInfo.InvariantCulture, $"frame {n}: rendered, but another worker took it over meanwhile (this one was paused past its lease?); its result was not put in place, the other's stands"));
                continue;
            }
            catch (OperationCanceledException)
            {
                Release(n);
                _log.Info(string.Create(CultureInfo.InvariantCulture, $"stopped: frame {n} handed back"));
                throw;
            }
            catch (Exception e) when (e is not (IOException or UnauthorizedAccessException or ControlLockTimeoutException or ControlFileException or OutOfMemoryException))
            {
                // The render itself threw: count it against the frame and go on, so one bad frame cannot stop the
                // farm, nor be retried forever. Faults of the machine (I/O, the lock, memory) stop this worker instead.
                Retry(n, e);
                continue;
            }
            catch
            {
                Release(n);
                throw;
            }

            if (Finish(n, took.Elapsed, processor.Version))
            {
                _log.Finished(n, summary);
                done.Add(n);
            }
            else
            {
                _log.Info(string.Create(CultureInfo.InvariantCulture, $"frame {n}: rendered, but its line was reset or taken over meanwhile; left as it is"));
            }
        }

        return done;
    }

    /// <summary>Claims the first frame that is pending or whose lease lapsed, under the lock.</summary>
    /// <returns>The frame (or null), whether others hold frames, and the counts for the log.</returns>
    public (int? Frame, bool OthersBusy, int Remaining, int Total) Claim() => Claim(null);

    /// <summary>Claims as <see cref="Claim()"/> does, after the processor has seen the file as it stands.</summary>
    /// <param name="processor">The processor that will render the frame, or null.</param>
    /// <returns>The frame (or null), whether others hold frames, and the counts for the log.</returns>
    public (int? Frame, bool OthersBusy, int Remaining, int Total) Claim(IFrameProcessor? processor)
    {
        return _store.Update(file =>
        {
            if (processor?.Prepare(file) is string prepared)
            {
                _log.Info(prepared);
            }

            DateTimeOffset now = DateTimeOffset.UtcNow; // under the lock: waiting for it does not eat into the lease
            IEnumerable<KeyValuePair<int, FrameEntry>> mine = file.Frames.Where(f => _options.Frames is null || _options.Frames.Contains(f.Key));
            int total = 0, remaining = 0;
            bool othersBusy = false;
            int? pick = null;
            int failed = 0, tries = 0;
            var changes = new List<KeyValuePair<int, FrameEntry>>(); // frames given up or restored, written with the claim
            foreach ((int frame, FrameEntry listed) in mine)
            {
                total++;
                FrameEntry entry = listed;

                // An editor's stale snapshot saved over the file can put back this worker's old claim of a frame it
                // has finished since: the farm would wait out a lease for a frame whose PNG is in place. Restored.
                bool restore;
                lock (_held)
                {
                    restore = entry.Status == FrameStatus.Processing && entry.Holder == _options.Name && !_held.ContainsKey(frame)
                        && _finished.TryGetValue(frame, out entry);
                }

                if (restore)
                {
                    changes.Add(new(frame, entry));
                    _log.Info(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: its line showed this worker's old claim (a stale copy of the file saved over it?); restored to finished, as this worker finished it"));
                }
                else
                {
                    entry = listed;
                }

                bool free = entry.Status == FrameStatus.Pending || entry.IsStale(now);

                // A lapsed claim is a try that did not finish: its holder vanished (killed, crashed, out of memory, or
                // a frame that ends the process). Counted on the line, so a frame that kills every worker that takes
                // it is marked failed after --max-failures tries instead of going round the farm for ever.
                int before = entry.Failures + (entry.IsStale(now) ? 1 : 0);
                if (entry.IsStale(now) && before >= _options.MaxFailures)
                {
                    FrameEntry line = FrameEntry.Failure(_options.Name, now, string.Create(CultureInfo.InvariantCulture,
                        $"claimed {before} times and never finished: each holder vanished with its lease (the last, {entry.Holder}), as when a frame kills or hangs the worker"));
                    changes.Add(new(frame, line));
                    _log.Info(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: {line.Reason}; marked failed"));
                    failed++;
                    continue;
                }

                failed += entry.Status == FrameStatus.Failed ? 1 : 0;
                remaining += entry.Status is FrameStatus.Finished or FrameStatus.Failed ? 0 : 1;
                othersBusy |= entry.Status == FrameStatus.Processing && !entry.IsStale(now);
                if (free && pick is null)
                {
                    pick = frame;
                    tries = before;
                }
            }

            FailedCount = failed;
            ControlFile? changed = changes.Count > 0 ? file.WithFrames(changes) : null;
            if (pick is not int n)
            {
                return (changed, ((int?)null, othersBusy, remaining, total));
            }

            DateTimeOffset expiry = Expiry(now);
            lock (_held)
            {
                _held[n] = expiry;
                _failures[n] = tries;
            }

            return ((changed ?? file).With(n, new FrameEntry(FrameStatus.Processing, _options.Name, expiry, Failures: tries)), ((int?)n, othersBusy, remaining, total));
        });
    }

    /// <summary>Extends this worker's lease of a frame it holds; a failure is logged and retried at the next tick.</summary>
    /// <param name="frame">The frame.</param>
    public void Renew(int frame)
    {
        try
        {
            _store.Update(f =>
            {
                if (!Holds(f, frame))
                {
                    return ((ControlFile?)null, false);
                }

                DateTimeOffset expiry = Expiry(DateTimeOffset.UtcNow);
                lock (_held)
                {
                    _held[frame] = expiry;
                }

                return (f.With(frame, f.Frames[frame] with { LeaseExpiry = expiry }), true);
            });
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException or ControlLockTimeoutException or ControlFileException)
        {
            // A missed renewal is retried at the next tick; the lease has two more thirds to run.
            _log.Info($"lease renewal for frame {frame} failed: {e.Message}");
        }
    }

    /// <summary>
    /// Marks a frame finished, once its result is in place, if its line is still this worker's claim; the line records
    /// this worker, the time and how long the frame took.
    /// </summary>
    /// <param name="frame">The frame.</param>
    /// <param name="took">How long its processing took.</param>
    /// <returns>False when the line was reset or taken over meanwhile (it is left as it is).</returns>
    /// <param name="version">What the frame was made with (a settings fingerprint), or null.</param>
    public bool Finish(int frame, TimeSpan took, string? version = null)
    {
        try
        {
            FrameEntry done = FrameEntry.Done(_options.Name, DateTimeOffset.UtcNow, took) with { Version = version };
            bool finished = _store.Update(f => Holds(f, frame)
                ? (f.With(frame, done), true)
                : ((ControlFile?)null, false));
            if (finished)
            {
                lock (_held)
                {
                    _finished[frame] = done;
                }
            }
            _store.Faults.Reached("finished");
            return finished;
        }
        finally
        {
            Forget(frame);
        }
    }

    /// <summary>Gets how many of this worker's frames were failed at the last <see cref="Claim()"/>.</summary>
    public int FailedCount { get; private set; }

    /// <summary>
    /// Marks a frame this worker holds failed with the reason, so that no worker takes it again until it is reset;
    /// a failure to write that is logged (the lease lapses and another worker meets the same problem).
    /// </summary>
    /// <param name="frame">The frame.</param>
    /// <param name="reason">Why.</param>
    public void Fail(int frame, string reason)
    {
        _log.Info(EndClaim(frame, FrameEntry.Failure(_options.Name, DateTimeOffset.UtcNow, reason), out string? fault) switch
        {
            true => string.Create(CultureInfo.InvariantCulture, $"frame {frame} failed: {reason}; marked failed, going on"),
            false => string.Create(CultureInfo.InvariantCulture, $"frame {frame} failed: {reason}; its line was reset or taken over meanwhile, left as it is"),
            null => $"frame {frame} failed ({reason}) but could not be marked so ({fault}); its lease will lapse",
        });
    }

    /// <summary>
    /// Counts a thrown render against a frame this worker holds: back to pending with the count and the error, or
    /// failed once it has thrown <see cref="WorkerOptions.MaxFailures"/> times.
    /// </summary>
    /// <param name="frame">The frame.</param>
    /// <param name="error">What the render threw.</param>
    public void Retry(int frame, Exception error)
    {
        ArgumentNullException.ThrowIfNull(error);
        int failures;
        lock (_held)
        {
            failures = (_failures.TryGetValue(frame, out int before) ? before : 0) + 1;
        }

        string reason = $"{error.GetType().Name}: {error.Message}";
        if (failures >= _options.MaxFailures)
        {
            Fail(frame, string.Create(CultureInfo.InvariantCulture, $"its render threw {failures} times, last {reason}"));
            return;
        }

        _log.Info(EndClaim(frame, FrameEntry.Retry(_options.Name, DateTimeOffset.UtcNow, failures, reason), out string? fault) is null
            ? $"could not hand frame {frame} back ({fault}); its lease will lapse"
            : string.Create(CultureInfo.InvariantCulture, $"frame {frame}: its render threw ({reason}); handed back, {failures} of {_options.MaxFailures} tries used"));
    }

    /// <summary>Hands a frame this worker holds back to pending; a failure is logged (its lease will lapse).</summary>
    /// <param name="frame">The frame.</param>
    public void Release(int frame)
    {
        if (EndClaim(frame, FrameEntry.Pending, out string? fault) is null)
        {
            _log.Info($"could not hand frame {frame} back ({fault}); its lease will lapse");
        }
    }

    /// <summary>
    /// Ends this worker's claim of a frame by writing <paramref name="entry"/>, if the line is still its claim.
    /// </summary>
    /// <returns>True when written, false when the line was reset or taken over (left as it is), null when the file
    /// could not be changed (<paramref name="fault"/> says why; the lease will lapse).</returns>
    private bool? EndClaim(int frame, FrameEntry entry, out string? fault)
    {
        fault = null;
        try
        {
            return _store.Update(f => Holds(f, frame) ? (f.With(frame, entry), true) : ((ControlFile?)null, false));
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException or ControlLockTimeoutException or ControlFileException)
        {
            fault = e.Message;
            return null;
        }
        finally
        {
            Forget(frame);
        }
    }

    /// <summary>Runs <paramref name="commit"/> under the lock while <paramref name="frame"/> is still this worker's claim.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="commit">What puts its result in place.</param>
    /// <returns>False when the claim was lost (nothing was run).</returns>
    public bool CommitWhileHeld(int frame, Action commit)
    {
        ArgumentNullException.ThrowIfNull(commit);
        return _store.Update(f =>
        {
            if (!Holds(f, frame))
            {
                return ((ControlFile?)null, false);
            }

            commit();
            return ((ControlFile?)null, true);
        });
    }

    /// <summary>Drops what this worker remembers of a claim it no longer holds.</summary>
    private void Forget(int frame)
    {
        lock (_held)
        {
            _held.Remove(frame);
            _failures.Remove(frame);
        }
    }

    /// <summary>Whether a frame's line is this worker's claim as it last wrote it: holder and lease expiry.</summary>
    private bool Holds(ControlFile file, int frame)
    {
        DateTimeOffset mine;
        lock (_held)
        {
            if (!_held.TryGetValue(frame, out mine))
            {
                return false;
            }
        }

        return file.Frames.TryGetValue(frame, out FrameEntry e) && e.Status == FrameStatus.Processing && e.Holder == _options.Name && e.LeaseExpiry == mine;
    }

    /// <summary>A lease's expiry from now, to the millisecond the control file keeps (so it compares equal when read back).</summary>
    private DateTimeOffset Expiry(DateTimeOffset now)
    {
        DateTimeOffset expiry = now + _options.Lease;
        return new DateTimeOffset(expiry.Ticks - (expiry.Ticks % TimeSpan.TicksPerMillisecond), TimeSpan.Zero);
    }

    /// <summary>A claim of this worker, as a processor sees it.</summary>
    private sealed class Claimed(FrameWorker worker, int frame) : IFrameClaim
    {
        public bool CommitWhileHeld(Action commit) => worker.CommitWhileHeld(frame, commit);
    }
}
