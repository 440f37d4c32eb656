using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Runtime.InteropServices;
using System.Threading;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using Spectre.Console;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray render CONTROL</c>: a worker of the frame queue. Start it on every machine against one control
/// file on a shared folder; each claims pending frames, renders them along the scene generator's path and writes
/// PNG frames until the animation is done.
/// </summary>
public sealed class RenderCommand : Command
{
    /// <summary>Exit code of a worker stopped by Ctrl+C or SIGTERM (its frame handed back).</summary>
    public const int ExitCancelled = 130;

    /// <summary>Creates the command.</summary>
    public RenderCommand()
        : base("render", "Render the frames of a control file as one of many workers (claims frames, renews their leases, writes PNGs).")
    {
        Arguments.Add(ControlArgument);
        foreach (Option option in new Option[] { WorkerOption, LeaseOption, WaitOption, ExitWhenIdleOption, MaxFailuresOption, FramesOption, FrameIndexEnvOption, FrameNumberEnvOption, FrameTimeLimitOption, ThreadsOption, LockTimeoutOption, OwnerLockOption, AllowOutsideOption })
        {
            Options.Add(option);
        }

        SetAction(Execute);
    }

    /// <summary>Gets the control file argument.</summary>
    public Argument<FileInfo> ControlArgument { get; } = new("CONTROL_FILE") { Description = "The control file (on a shared folder for a LAN)." };

    /// <summary>Gets --worker.</summary>
    public Option<string> WorkerOption { get; } = new("--worker") { Description = "This worker's name in processing lines (default: HOST:PID, this machine's name and the process id).", HelpName = "NAME" };

    /// <summary>Gets --lease.</summary>
    public Option<double> LeaseOption { get; } = new("--lease") { Description = "Seconds a claim lasts unless renewed; renewed every third of it while rendering. A crashed worker's frame returns to the pool when it lapses.", DefaultValueFactory = _ => WorkerOptions.DefaultLease.TotalSeconds };

    /// <summary>Gets --wait.</summary>
    public Option<bool> WaitOption { get; } = new("--wait") { Description = "Keep polling while other workers hold frames, taking over any whose lease lapses, until every frame is finished. The default without --frames or --frame-index-env; with them, wait for those frames too." };

    /// <summary>Gets --max-failures.</summary>
    public Option<int> MaxFailuresOption { get; } = new("--max-failures") { Description = "Times a frame's render may throw (on any workers) before the frame is marked failed with the error; the other frames go on.", DefaultValueFactory = _ => WorkerOptions.DefaultMaxFailures };

    /// <summary>Gets --exit-when-idle.</summary>
    public Option<bool> ExitWhenIdleOption { get; } = new("--exit-when-idle") { Description = "Exit as soon as nothing is left to claim, even while other workers' frames are processing (for schedulers that start a worker per slot)." };

    /// <summary>Gets --frames.</summary>
    public Option<string?> FramesOption { get; } = new("--frames") { Description = "Render only these frames, e.g. 1-100:2,150 (through the same claim protocol).", HelpName = "LIST" };

    /// <summary>Gets --frame-index-env.</summary>
    public Option<string?> FrameIndexEnvOption { get; } = new("--frame-index-env") { Description = "Render one frame: the N-th of the control file's frames (0 is its first, whatever its number), N from this environment variable (SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, $(Process) in HTCondor), so an array 0..count-1 renders any film.", HelpName = "NAME" };

    /// <summary>Gets --frame-time-limit.</summary>
    public Option<double> FrameTimeLimitOption { get; } = new("--frame-time-limit") { Description = "Seconds a frame (its scene and its render) may take before it is given up as that frame's failure, counted against --max-failures; a hung generator is abandoned. 0: 20 times the film's median frame time so far, at least 120 s (an hour before any frame is finished).", DefaultValueFactory = _ => 0, HelpName = "SECONDS" };

    /// <summary>Gets --frame-number-env.</summary>
    public Option<string?> FrameNumberEnvOption { get; } = new("--frame-number-env") { Description = "Render the one frame whose number is in this environment variable (for schedulers that hand out frame numbers).", HelpName = "NAME" };

    /// <summary>Gets --threads.</summary>
    public Option<int> ThreadsOption { get; } = new(Parameters.Threads.Flag) { Description = Parameters.Threads.Help, DefaultValueFactory = _ => 0 };

    /// <summary>Gets --allow-outside.</summary>
    public Option<bool> AllowOutsideOption { get; } = new("--allow-outside") { Description = "Trust the control file to name an output folder and textures outside its own folder, or through symbolic links (off: see the README's trust model)." };

    /// <summary>Gets --owner-lock.</summary>
    public Option<bool> OwnerLockOption { get; } = new("--owner-lock") { Description = "Always take CONTROL.lock.owner (a lock that needs no flock) as well. Workers do this by themselves when they find the share's locks do not exclude; see the README's \"Shares that do not lock\"." };

    /// <summary>Gets --lock-timeout.</summary>
    public Option<double> LockTimeoutOption { get; } = new("--lock-timeout") { Description = "Seconds to keep trying for the control file's lock before giving up.", DefaultValueFactory = _ => 60.0 };

    private int Execute(ParseResult parse)
    {
        TextWriter output = parse.InvocationConfiguration.Output;
        FileInfo control = parse.GetValue(ControlArgument)!;
        string worker = parse.GetValue(WorkerOption) ?? WorkerOptions.DefaultName();
        double lease = parse.GetValue(LeaseOption);
        if (WorkerOptions.CheckLease(lease) is string leaseError)
        {
            throw new UsageException("--lease: " + leaseError);
        }

        if (WorkerOptions.CheckName(worker) is string nameError)
        {
            throw new UsageException("--worker: " + nameError);
        }

        double lockTimeout = parse.GetValue(LockTimeoutOption);
        if (!(lockTimeout >= 0 && lockTimeout <= 86_400))
        {
            throw new UsageException("--lock-timeout: must be 0 to 86400 seconds");
        }

        int threads = parse.GetValue(ThreadsOption);
        if (RenderSettings.CheckThreads(threads) is string threadsError)
        {
            throw new UsageException("--threads: " + threadsError);
        }

        (SortedSet<int>? frames, int? index) = Frames(parse);
        IFaultHook faults = EnvironmentFaultHook.FromEnvironment();
        TextWriter warnings = parse.InvocationConfiguration.Error;
        var store = new ControlStore(control.FullName)
        {
            LockTimeout = TimeSpan.FromSeconds(lockTimeout),
            Faults = faults,
            AlwaysOwnerFile = parse.GetValue(OwnerLockOption),
            Holder = worker,
            Warning = message => warnings.WriteLine("warning: " + message),
        };
        // By default a worker sees the film finished: it stays while others' frames are processing and takes over any
        // whose lease lapses (a crashed worker's). A scheduler's worker with its own frames renders them and exits.
        bool exitWhenIdle = parse.GetValue(ExitWhenIdleOption);
        if (exitWhenIdle && parse.GetValue(WaitOption))
        {
            throw new UsageException("--wait and --exit-when-idle: give one of them");
        }

        bool wait = parse.GetValue(WaitOption) || (!exitWhenIdle && frames is null && index is null);
        int maxFailures = parse.GetValue(MaxFailuresOption);
        if (maxFailures is < 1 or > 100)
        {
            throw new UsageException("--max-failures: must be from 1 to 100");
        }


        using var cancel = new CancellationTokenSource();
        using PosixSignalRegistration interrupt = PosixSignalRegistration.Create(PosixSignal.SIGINT, Stop);
        using PosixSignalRegistration terminate = PosixSignalRegistration.Create(PosixSignal.SIGTERM, Stop);
        void Stop(PosixSignalContext context)
        {
            context.Cancel = true; // hand the frame back before exiting, not die mid-write
            cancel.Cancel();
        }

        try
        {
            // Workers replace the control file: a link or a device there is refused before anything else happens.
            if (FileKinds.OutputProblem(store.Path) is string notReplaceable)
            {
                throw new UsageException($"{store.Path} {notReplaceable}");
            }

            // The control file is compiled once; every frame this worker may render is checked before it claims any.
            ControlFile atStart = store.Read();
            RenderJob job = RenderJob.Compile(atStart, store.Path, parse.GetValue(AllowOutsideOption));

            // Settings edited by hand since control init or control set wrote them are taken as they stand while no
            // finished frame was made with others; otherwise the film would be a mix, and the worker says what to do.
            if (RenderJob.DeclaredFingerprint(atStart) is string declared && declared != job.Fingerprint
                && atStart.Frames.Values.Count(f => f.Status == FrameStatus.Finished && f.Version is string v && v != job.Fingerprint) is int made and > 0)
            {
                throw new UsageException($"{store.Path}: its settings or scene file were edited by hand since control set wrote them (fingerprint {declared}, now {job.Fingerprint}), and {Words.Plural(made, "finished frame")} {(made == 1 ? "was" : "were")} made with other settings: run graviray control set {store.Path} to accept the edit (and control reset --outdated to render those frames again), then start the workers");
            }
            if (job.Render.MemoryProblem(GC.GetGCMemoryInfo().TotalAvailableMemoryBytes) is string memory)
            {
                throw new UsageException($"{store.Path}:{job.SizeLine}: {memory}");
            }

            job.CheckInputs();
            job.CheckOutputFolder();
            if (ClockSkew.Warning(ClockSkew.Measure(store.Folder)) is string skew)
            {
                warnings.WriteLine("warning: " + skew);
            }

            ControlFile file = store.Read();
            if (index is int n)
            {
                // The scheduler's index counts the file's frames in order, so frames 4400-4450:10 are indexes 0 to 5.
                int[] listed = [.. file.Frames.Keys.Order()];
                frames = n < listed.Length
                    ? [listed[n]]
                    : throw new UsageException(string.Create(CultureInfo.InvariantCulture, $"--frame-index-env: index {n} ({parse.GetValue(FrameIndexEnvOption)}) is past the last of the {listed.Length} frames {store.Path} lists (indexes 0 to {listed.Length - 1})"));
            }

            var options = new WorkerOptions(worker, TimeSpan.FromSeconds(lease), wait, frames, MaxFailures: maxFailures);
            if (frames is not null && frames.Where(f => !file.Frames.ContainsKey(f)).ToArray() is { Length: > 0 } missing)
            {
                throw new UsageException($"--frames: not in {store.Path}: {string.Join(", ", missing.Take(20))}{(missing.Length > 20 ? $" and {missing.Length - 20} more" : string.Empty)}");
            }

            job.ValidateFrames(file.Frames.Keys.Where(f => frames is null || frames.Contains(f)));

            // Textures are loaded before a claim: a bad texture stops this worker with nothing changed on disk.
            Textures.For(job.BaseScene);

            // Temporary files of workers killed mid-write, by holder and age (never a live worker's).
            foreach (string stale in AtomicFile.RemoveStale(store.Folder).Concat(AtomicFile.RemoveStale(job.OutputFolder)))
            {
                output.WriteLine($"removed a killed worker's temporary file {stale}");
            }
            double limitSeconds = parse.GetValue(FrameTimeLimitOption);
            if (!(limitSeconds >= 0 && limitSeconds <= 7 * 86400))
            {
                throw new UsageException("--frame-time-limit: must be from 0 (automatic) to 604800 seconds");
            }

            var processor = new FrameRenderProcessor(job, threads, Textures.For, faults)
            {
                TimeLimit = limitSeconds > 0 ? TimeSpan.FromSeconds(limitSeconds) : AutomaticTimeLimit(file),
            };
            FrameWorker? runner = null;
            if (GravirayCli.Interactive)
            {
                IReadOnlyList<int> done = [];
                AnsiConsole.Progress()
                    .AutoClear(false)
                    .Columns(new TaskDescriptionColumn(), new ProgressBarColumn(), new PercentageColumn(), new RemainingTimeColumn(), new SpinnerColumn())
                    .Start(context =>
                    {
                        var log = new ProgressLog(context.AddTask("frames"));
                        runner = new FrameWorker(store, options, log);
                        done = runner.Run(processor, cancel.Token);
                    });
                AnsiConsole.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{worker}: rendered {Words.Plural(done.Count, "frame")}"));
            }
            else
            {
                var log = new LineLog(output, worker);
                runner = new FrameWorker(store, options, log);
                IReadOnlyList<int> done = runner.Run(processor, cancel.Token);
                log.Info(string.Create(CultureInfo.InvariantCulture, $"rendered {Words.Plural(done.Count, "frame")}"));
            }

            // Stopped by a signal while it waited for other workers' frames: not done, and a scheduler must not read 0.
            if (cancel.IsCancellationRequested)
            {
                return ExitCancelled;
            }

            // The film is not whole while frames are marked failed: say so to a scheduler too.
            return runner is { FailedCount: > 0 } ? GravirayCli.ExitFramesFailed : GravirayCli.ExitOk;
        }
        catch (OperationCanceledException)
        {
            return ExitCancelled;
        }
        catch (ControlFileException e)
        {
            throw new UsageException(e.Message, e);
        }
        catch (TextureException e)
        {
            throw new UsageException(e.Message, e);
        }
        catch (OutputFolderException e)
        {
            throw new UsageException(e.Message, e);
        }
    }

    /// <summary>20 times the median time of the film's finished frames, at least 2 minutes; an hour before there are three.</summary>
    private static TimeSpan AutomaticTimeLimit(ControlFile file)
    {
        double[] took = [.. file.Frames.Values.Where(f => f.Status == FrameStatus.Finished && f.Took is not null).Select(f => f.Took!.Value.TotalSeconds).Order()];
        return took.Length < 3 ? TimeSpan.FromHours(1) : TimeSpan.FromSeconds(Math.Max(120, 20 * took[took.Length / 2]));
    }

    /// <summary>The frames this worker may take: a list, a frame number, or an index into the file's frames (resolved once it is read).</summary>
    private (SortedSet<int>? Frames, int? Index) Frames(ParseResult parse)
    {
        string? list = parse.GetValue(FramesOption);
        string? indexVariable = parse.GetValue(FrameIndexEnvOption);
        string? numberVariable = parse.GetValue(FrameNumberEnvOption);
        if ((list is null ? 0 : 1) + (indexVariable is null ? 0 : 1) + (numberVariable is null ? 0 : 1) > 1)
        {
            throw new UsageException("--frames, --frame-index-env and --frame-number-env: give one of them");
        }

        if ((indexVariable ?? numberVariable) is string variable)
        {
            string option = indexVariable is not null ? "--frame-index-env" : "--frame-number-env";
            string? value = Environment.GetEnvironmentVariable(variable);
            if (!int.TryParse(value?.Trim(), NumberStyles.None, CultureInfo.InvariantCulture, out int n))
            {
                throw new UsageException(value is null
                    ? $"{option}: environment variable {variable} is not set"
                    : $"{option}: environment variable {variable} holds '{value}', not {(indexVariable is not null ? "an index (0, 1, 2, ...)" : "a frame number")}");
            }

            return indexVariable is not null ? (null, n) : ([n], null);
        }

        if (list is null)
        {
            return (null, null);
        }

        return FrameList.TryParse(list, out SortedSet<int> frames, out string? error) ? (frames, null) : throw new UsageException("--frames: " + error);
    }

    /// <summary>Plain, timestamped lines: for logs and redirected output.</summary>
    private sealed class LineLog(TextWriter output, string worker) : IWorkerLog
    {

        public void Claimed(int frame, int remaining, int total) =>
            Line(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: claimed ({remaining} of {Words.Plural(total, "frame")} left)"));

        public void Finished(int frame, string summary)
        {
            Line(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: {summary}"));
        }

        public void Info(string message) => Line(message);

        private void Line(string message)
        {
            output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{DateTimeOffset.UtcNow:yyyy-MM-dd'T'HH:mm:ss.fff'Z'} {worker} {message}"));
            output.Flush();
        }
    }

    /// <summary>A live progress bar (frame, percentage, ETA) with a summary line per frame above it.</summary>
    private sealed class ProgressLog(ProgressTask task) : IWorkerLog
    {
        public void Claimed(int frame, int remaining, int total)
        {
            task.MaxValue = total;
            task.Value = total - remaining;
            task.Description = string.Create(CultureInfo.InvariantCulture, $"frame {frame}");
        }

        public void Finished(int frame, string summary)
        {
            task.Increment(1);
            AnsiConsole.MarkupLine(Markup.Escape(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: {summary}")));
        }

        public void Info(string message) => AnsiConsole.MarkupLine(Markup.Escape(message));
    }
}

/// <summary>Loads (and caches per path) the textures a scene needs.</summary>
internal static class Textures
{
    private static readonly Dictionary<string, Texture> s_cache = new(StringComparer.Ordinal);

    public static (Texture? Sky, Texture? Disc) For(SceneDescription scene)
    {
        Texture? sky = (scene.Effects & Effects.Sky) != 0 ? Load(scene.SkyTexture ?? DefaultTextures.Sky) : null;
        bool texturedDisc = (scene.Effects & Effects.Disc) != 0 && (scene.Effects & Effects.Blackbody) == 0;
        Texture? disc = texturedDisc ? Load(scene.DiscTexture ?? DefaultTextures.Disc) : null;
        return (sky, disc);
    }

    private static Texture Load(string path)
    {
        lock (s_cache)
        {
            if (!s_cache.TryGetValue(path, out Texture? texture))
            {
                texture = Texture.Load(path);
                s_cache[path] = texture;
            }

            return texture;
        }
    }
}
