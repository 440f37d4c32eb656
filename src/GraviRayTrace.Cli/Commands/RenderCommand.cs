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
    private readonly Terminal _terminal;

    /// <summary>Exit code of a worker stopped by Ctrl+C or SIGTERM (its frame handed back).</summary>
    public const int ExitCancelled = 130;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public RenderCommand(Terminal? terminal = null)
        : base("render", "Render the frames of a control file as one of many workers (claims frames, renews their leases, writes PNGs).")
    {
        _terminal = terminal ?? Terminal.Redirected;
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

    /// <summary>What the options ask of this worker, every one checked before anything on disk is read.</summary>
    private sealed record WorkerRequest(
        FileInfo Control,
        string Worker,
        double Lease,
        double LockTimeout,
        int Threads,
        SortedSet<int>? Frames,
        int? Index,
        bool Wait,
        int MaxFailures,
        double FrameTimeLimit,
        bool AllowOutside,
        bool OwnerLock);

    /// <summary>The worker's stages: its options, the control file, the job and its inputs, the frames it may take, the run.</summary>
    private int Execute(ParseResult parse)
    {
        WorkerRequest request = ReadOptions(parse);
        TextWriter output = parse.InvocationConfiguration.Output;
        TextWriter warnings = parse.InvocationConfiguration.Error;
        IFaultHook faults = EnvironmentFaultHook.FromEnvironment();
        var store = new ControlStore(request.Control.FullName)
        {
            LockTimeout = TimeSpan.FromSeconds(request.LockTimeout),
            Faults = faults,
            AlwaysOwnerFile = request.OwnerLock,
            Holder = request.Worker,
            Warning = message => warnings.WriteLine("warning: " + message),
        };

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
            RenderJob job = PrepareJob(store, request, warnings);
            (ControlFile file, WorkerOptions options) = PlanFrames(store, job, request, parse.GetValue(FrameIndexEnvOption));

            // Temporary files of workers killed mid-write, by holder and age (never a live worker's).
            foreach (string stale in AtomicFile.RemoveStale(store.Folder).Concat(AtomicFile.RemoveStale(job.OutputFolder)))
            {
                output.WriteLine($"removed a killed worker's temporary file {stale}");
            }

            var processor = new FrameRenderProcessor(job, request.Threads, Textures.For, faults)
            {
                TimeLimit = request.FrameTimeLimit > 0 ? TimeSpan.FromSeconds(request.FrameTimeLimit) : AutomaticTimeLimit(file),
            };
            FrameWorker runner = Run(store, options, processor, output, cancel.Token);

            // Stopped by a signal while it waited for other workers' frames: not done, and a scheduler must not read 0.
            if (cancel.IsCancellationRequested)
            {
                return ExitCancelled;
            }

            // The film is not whole while frames are marked failed: say so to a scheduler too.
            return runner.FailedCount > 0 ? GravirayCli.ExitFramesFailed : GravirayCli.ExitOk;
        }
        catch (OperationCanceledException)
        {
            return ExitCancelled;
        }
    }

    /// <summary>The options, each checked for its own form (exit 2 naming it, nothing read or written yet).</summary>
    private WorkerRequest ReadOptions(ParseResult parse)
    {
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

        double limitSeconds = parse.GetValue(FrameTimeLimitOption);
        if (!(limitSeconds >= 0 && limitSeconds <= 7 * 86400))
        {
            throw new UsageException("--frame-time-limit: must be from 0 (automatic) to 604800 seconds");
        }

        return new WorkerRequest(parse.GetValue(ControlArgument)!, worker, lease, lockTimeout, threads, frames, index, wait, maxFailures, limitSeconds, parse.GetValue(AllowOutsideOption), parse.GetValue(OwnerLockOption));
    }

    /// <summary>
    /// The control file compiled once, and everything a frame will need checked before any claim: hand edits against
    /// finished frames, memory, textures, the output folder, the clock.
    /// </summary>
    private static RenderJob PrepareJob(ControlStore store, WorkerRequest request, TextWriter warnings)
    {
        // Workers replace the control file: a link or a device there is refused before anything else happens.
        if (FileKinds.OutputProblem(store.Path) is string notReplaceable)
        {
            throw new UsageException($"{store.Path} {notReplaceable}");
        }

        ControlFile atStart = store.Read();
        RenderJob job = RenderJob.Compile(atStart, store.Path, request.AllowOutside);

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

        return job;
    }

    /// <summary>The frames this worker may take (a scheduler's index resolved against the file), each checked renderable, and the textures loaded.</summary>
    private static (ControlFile File, WorkerOptions Options) PlanFrames(ControlStore store, RenderJob job, WorkerRequest request, string? indexVariable)
    {
        ControlFile file = store.Read();
        SortedSet<int>? frames = request.Frames;
        if (request.Index is int n)
        {
            // The scheduler's index counts the file's frames in order, so frames 4400-4450:10 are indexes 0 to 5.
            int[] listed = [.. file.Frames.Keys.Order()];
            frames = n < listed.Length
                ? [listed[n]]
                : throw new UsageException(string.Create(CultureInfo.InvariantCulture, $"--frame-index-env: index {n} ({indexVariable}) is past the last of the {listed.Length} frames {store.Path} lists (indexes 0 to {listed.Length - 1})"));
        }

        if (frames is not null && frames.Where(f => !file.Frames.ContainsKey(f)).ToArray() is { Length: > 0 } missing)
        {
            throw new UsageException($"--frames: not in {store.Path}: {string.Join(", ", missing.Take(20))}{(missing.Length > 20 ? $" and {missing.Length - 20} more" : string.Empty)}");
        }

        job.ValidateFrames(file.Frames.Keys.Where(f => frames is null || frames.Contains(f)));

        // Textures are loaded before a claim: a bad texture stops this worker with nothing changed on disk.
        Textures.For(job.BaseScene);
        return (file, new WorkerOptions(request.Worker, TimeSpan.FromSeconds(request.Lease), request.Wait, frames, MaxFailures: request.MaxFailures));
    }

    /// <summary>The claim loop, with a live bar on a terminal or a log line a frame.</summary>
    private FrameWorker Run(ControlStore store, WorkerOptions options, FrameRenderProcessor processor, TextWriter output, CancellationToken cancel)
    {
        if (!_terminal.Interactive)
        {
            var log = new LineLog(output, options.Name);
            var runner = new FrameWorker(store, options, log);
            IReadOnlyList<int> done = runner.Run(processor, cancel);
            log.Info(string.Create(CultureInfo.InvariantCulture, $"rendered {Words.Plural(done.Count, "frame")}"));
            return runner;
        }

        FrameWorker? live = null;
        IReadOnlyList<int> rendered = [];
        AnsiConsole.Progress()
            .AutoClear(false)
            .Columns(new TaskDescriptionColumn(), new ProgressBarColumn(), new PercentageColumn(), new RemainingTimeColumn(), new SpinnerColumn())
            .Start(context =>
            {
                live = new FrameWorker(store, options, new ProgressLog(context.AddTask("frames")));
                rendered = live.Run(processor, cancel);
            });
        AnsiConsole.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{options.Name}: rendered {Words.Plural(rendered.Count, "frame")}"));
        return live!;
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
