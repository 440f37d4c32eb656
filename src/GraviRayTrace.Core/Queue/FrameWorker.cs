using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Threading;
using GraviRayTrace.IO;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Queue;

/// <summary>How a worker behaves.</summary>
/// <param name="Name">Its name in processing lines (no spaces), for example host:pid.</param>
/// <param name="Lease">How long a claim lasts without renewal; it is renewed every third of it while rendering.</param>
/// <param name="Wait">Keep polling while frames are processing elsewhere (their leases may lapse).</param>
/// <param name="Frames">Only these frames (scheduler mode), or null for all.</param>
/// <param name="Threads">Render threads, 0 for all cores.</param>
/// <param name="Poll">How often to look again with <paramref name="Wait"/>.</param>
public sealed record WorkerOptions(string Name, TimeSpan Lease, bool Wait = false, IReadOnlySet<int>? Frames = null, int Threads = 0, TimeSpan? Poll = null)
{
    /// <summary>Gets the default lease.</summary>
    public static TimeSpan DefaultLease => TimeSpan.FromMinutes(5);

    /// <summary>A worker name from the machine and process: host:pid.</summary>
    /// <returns>The name.</returns>
    public static string DefaultName() => string.Create(CultureInfo.InvariantCulture, $"{Environment.MachineName.Replace(' ', '_')}:{Environment.ProcessId}");
}

/// <summary>A frame a worker finished.</summary>
/// <param name="Frame">The frame.</param>
/// <param name="Path">Its PNG.</param>
/// <param name="Report">What it cost.</param>
public sealed record FinishedFrame(int Frame, string Path, RenderReport Report);

/// <summary>What a worker tells its host (the console, a test).</summary>
public interface IWorkerLog
{
    /// <summary>A frame was claimed.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="remaining">Frames pending or processing (including this one).</param>
    /// <param name="total">Frames this worker may render.</param>
    void Claimed(int frame, int remaining, int total);

    /// <summary>A frame was finished.</summary>
    /// <param name="frame">The frame.</param>
    void Finished(FinishedFrame frame);

    /// <summary>Anything else worth a line.</summary>
    /// <param name="message">The message.</param>
    void Info(string message);
}

/// <summary>
/// One worker of the frame queue: claims a pending frame (or one whose lease lapsed), renders it along the scene
/// generator's path, writes its PNG (temporary file, then rename) and only then marks it finished, renewing its
/// lease while it renders. Cancelled (Ctrl+C, SIGTERM), it hands its frame back at once.
/// </summary>
public sealed class FrameWorker
{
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
        if (_options.Name.Any(char.IsWhiteSpace) || _options.Name.Length == 0)
        {
            throw new ArgumentException("a worker name must be non-empty without spaces", nameof(options));
        }
    }

    /// <summary>The PNG file of a frame in an output folder.</summary>
    /// <param name="folder">The output folder.</param>
    /// <param name="frame">The frame.</param>
    /// <returns>The path.</returns>
    public static string FramePath(string folder, int frame) => Path.Combine(folder, string.Create(CultureInfo.InvariantCulture, $"frame{frame:D5}.png"));

    /// <summary>The output folder of a control file (relative to the control file's folder).</summary>
    /// <param name="store">The store.</param>
    /// <param name="file">The file.</param>
    /// <returns>The full path.</returns>
    public static string OutputFolder(ControlStore store, ControlFile file) =>
        Path.GetFullPath(Path.Combine(store.Folder, file.OutputFolder));

    /// <summary>The scene and render settings of one frame, as every worker (and <c>still --scene</c>) computes them.</summary>
    /// <param name="store">The store (for relative texture paths).</param>
    /// <param name="file">The control file.</param>
    /// <param name="frame">The frame.</param>
    /// <param name="threads">Render threads.</param>
    /// <returns>The scene and settings.</returns>
    public static (SceneDescription Scene, RenderSettings Settings) FrameScene(ControlStore store, ControlFile file, int frame, int threads)
    {
        ArgumentNullException.ThrowIfNull(store);
        ArgumentNullException.ThrowIfNull(file);
        SceneDescription baseScene = file.BaseScene(store.Path);
        baseScene = baseScene with
        {
            SkyTexture = baseScene.SkyTexture is string sky ? Path.GetFullPath(Path.Combine(store.Folder, sky)) : null,
            DiscTexture = baseScene.DiscTexture is string disc ? Path.GetFullPath(Path.Combine(store.Folder, disc)) : null,
        };
        ISceneGenerator generator = file.FindGenerator(store.Path);
        if (frame < 0 || frame >= generator.FrameCount(file.Fps))
        {
            throw new ControlFileException($"{store.Path}: frame {frame} is beyond {generator.Name}'s path (frames 0 to {generator.FrameCount(file.Fps) - 1} at {file.Fps} fps)");
        }

        return (generator.Frame(baseScene, frame, file.Fps), new RenderSettings(file.Width, file.Height, file.Quality, file.Threshold, threads));
    }

    /// <summary>Renders frames until none is left (or, with Wait, none is pending or processing).</summary>
    /// <param name="textures">Loads the textures a scene needs.</param>
    /// <param name="cancel">Stops the worker; its frame is handed back.</param>
    /// <returns>The frames this worker finished.</returns>
    public IReadOnlyList<int> Run(Func<SceneDescription, (Texture? Sky, Texture? Disc)> textures, CancellationToken cancel)
    {
        ArgumentNullException.ThrowIfNull(textures);
        ControlFile first = _store.Read();
        string output = OutputFolder(_store, first);
        CheckWritable(output);
        foreach (int frame in first.Frames.Keys.Where(f => _options.Frames is null || _options.Frames.Contains(f)))
        {
            FrameScene(_store, first, frame, _options.Threads); // every frame's scene is valid before anything is claimed
        }

        var done = new List<int>();
        while (!cancel.IsCancellationRequested)
        {
            (int? frame, bool othersBusy, int remaining, int total) = Claim();
            if (frame is not int n)
            {
                if (othersBusy && _options.Wait)
                {
                    _log.Info("nothing to claim; waiting for frames other workers hold");
                    cancel.WaitHandle.WaitOne(_options.Poll ?? TimeSpan.FromSeconds(Math.Max(1, _options.Lease.TotalSeconds / 4)));
                    continue;
                }

                _log.Info(othersBusy ? "nothing to claim; other workers are finishing the rest" : "every frame is finished");
                break;
            }

            _log.Claimed(n, remaining, total);
            FaultInjection.Point("claimed");
            try
            {
                done.Add(RenderClaimed(n, textures, cancel));
            }
            catch (OperationCanceledException)
            {
                Release(n);
                _log.Info(string.Create(CultureInfo.InvariantCulture, $"stopped: frame {n} handed back"));
                throw;
            }
            catch
            {
                Release(n);
                throw;
            }
        }

        return done;
    }

    private static void CheckWritable(string folder)
    {
        try
        {
            Directory.CreateDirectory(folder);
            string probe = Path.Combine(folder, ".graviray-write-test-" + Guid.NewGuid().ToString("N"));
            File.WriteAllBytes(probe, []);
            File.Delete(probe);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            throw new OutputFolderException($"output folder {folder} is not writable: {e.Message}", e);
        }
    }

    private (int? Frame, bool OthersBusy, int Remaining, int Total) Claim()
    {
        DateTimeOffset now = DateTimeOffset.UtcNow;
        return _store.Update(file =>
        {
            IEnumerable<KeyValuePair<int, FrameEntry>> mine = file.Frames.Where(f => _options.Frames is null || _options.Frames.Contains(f.Key));
            int total = 0, remaining = 0;
            bool othersBusy = false;
            int? pick = null;
            foreach ((int frame, FrameEntry entry) in mine)
            {
                total++;
                remaining += entry.Status == FrameStatus.Finished ? 0 : 1;
                bool free = entry.Status == FrameStatus.Pending || entry.IsStale(now);
                othersBusy |= entry.Status == FrameStatus.Processing && !entry.IsStale(now);
                if (free && pick is null)
                {
                    pick = frame;
                }
            }

            if (pick is not int n)
            {
                return ((ControlFile?)null, ((int?)null, othersBusy, remaining, total));
            }

            return (file.With(n, new FrameEntry(FrameStatus.Processing, _options.Name, now + _options.Lease)), ((int?)n, othersBusy, remaining, total));
        });
    }

    private int RenderClaimed(int frame, Func<SceneDescription, (Texture? Sky, Texture? Disc)> textures, CancellationToken cancel)
    {
        ControlFile file = _store.Read();
        (SceneDescription scene, RenderSettings settings) = FrameScene(_store, file, frame, _options.Threads);
        (Texture? sky, Texture? disc) = textures(scene);
        using var renewal = new Timer(_ => Renew(frame), null, _options.Lease / 3, _options.Lease / 3);
        Frame image = new FrameRenderer(scene, settings, sky, disc).Render(cancel);
        FaultInjection.Point("rendered");
        string path = FramePath(OutputFolder(_store, file), frame);
        FrameImage.SavePng(image, path);
        FaultInjection.Point("png-written");
        renewal.Change(Timeout.Infinite, Timeout.Infinite);

        // Finished only now that the PNG is in place. If our lease lapsed and another worker took the frame, its
        // result will be the same bytes; either of us may mark it.
        _store.Update(f => f.Frames.TryGetValue(frame, out FrameEntry e) && e.Status != FrameStatus.Finished
            ? (f.With(frame, new FrameEntry(FrameStatus.Finished)), true)
            : ((ControlFile?)null, false));
        FaultInjection.Point("finished");
        _log.Finished(new FinishedFrame(frame, path, image.Report));
        return frame;
    }

    private void Renew(int frame)
    {
        try
        {
            _store.Update(f => f.Frames.TryGetValue(frame, out FrameEntry e) && e.Status == FrameStatus.Processing && e.Holder == _options.Name
                ? (f.With(frame, e with { LeaseExpiry = DateTimeOffset.UtcNow + _options.Lease }), true)
                : ((ControlFile?)null, false));
        }
        catch (Exception e) when (e is IOException or ControlLockTimeoutException or ControlFileException)
        {
            // A missed renewal is retried at the next tick; the lease has two more thirds to run.
            _log.Info($"lease renewal for frame {frame} failed: {e.Message}");
        }
    }

    private void Release(int frame)
    {
        try
        {
            _store.Update(f => f.Frames.TryGetValue(frame, out FrameEntry e) && e.Status == FrameStatus.Processing && e.Holder == _options.Name
                ? (f.With(frame, FrameEntry.Pending), true)
                : ((ControlFile?)null, false));
        }
        catch (Exception e) when (e is IOException or ControlLockTimeoutException or ControlFileException)
        {
            _log.Info($"could not hand frame {frame} back ({e.Message}); its lease will lapse");
        }
    }
}

/// <summary>The control file's output folder cannot be written; nothing was claimed.</summary>
public sealed class OutputFolderException : IOException
{
    /// <summary>Creates the exception.</summary>
    public OutputFolderException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public OutputFolderException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public OutputFolderException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}
