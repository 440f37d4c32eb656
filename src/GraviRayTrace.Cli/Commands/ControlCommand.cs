using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray control init|status|reset</c>: make, inspect and repair control files.</summary>
public sealed class ControlCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public ControlCommand(Terminal? terminal = null)
        : base("control", "Make, inspect and repair control files of the frame queue.")
    {
        _terminal = terminal ?? Terminal.Redirected;
        Subcommands.Add(Init());
        Subcommands.Add(Status(_terminal));
        Subcommands.Add(Reset());
        Subcommands.Add(Set());
    }

    private static Command Set()
    {
        Argument<FileInfo> control = ControlArgument();
        var pairs = new Argument<string[]>("KEY=VALUE") { Description = "Settings to give or change (" + string.Join(", ", Parameters.ControlFileKeys()) + "); KEY= with nothing after removes one (back to its default). None: accept the file's settings as they stand (after an edit by hand).", Arity = ArgumentArity.ZeroOrMore };
        var requeue = new Option<bool>("--requeue") { Description = "Also return to pending every finished frame made with other settings." };
        var command = new Command("set", "Change a film's settings, running or not: checked as a whole under the lock, with the finished frames they make outdated listed; workers take the change up at their next claim.") { control, pairs, requeue };
        command.SetAction(parse =>
        {
            var store = new ControlStore(parse.GetValue(control)!.FullName);
            Read(store); // a file that is not there or not a control file is the error, before the settings are read
            var changes = new List<KeyValuePair<string, string?>>();
            foreach (string pair in parse.GetValue(pairs) ?? [])
            {
                int equals = pair.IndexOf('=', StringComparison.Ordinal);
                string key = equals > 0 ? pair[..equals].Trim() : pair.Trim();
                if (equals <= 0)
                {
                    throw new UsageException($"{pair}: expected key=value");
                }

                string value = pair[(equals + 1)..].Trim();
                if (Parameters.ByKey(key) is not { } parameter || (parameter.Use & ParameterUse.ControlFile) == 0)
                {
                    throw new UsageException($"{key}: {RenderJob.UnknownKey(key)}");
                }

                if (!ControlFile.IsLineText(value))
                {
                    throw new UsageException($"{key}: a value cannot hold a line break or control character");
                }

                changes.Add(new(key, value.Length == 0 ? null : value));
            }

            bool again = parse.GetValue(requeue);
            (string before, string after, int outdated, int requeued) = store.Update(file =>
            {
                ControlFile next = file.WithSettings(changes, store.Path);
                RenderJob job;
                // The whole scene of every frame is checked before anything is written.
                job = RenderJob.Compile(next, store.Path, allowOutside: true);
                job.ValidateFrames(next.Frames.Keys);

                next = next.WithSettings([new(RenderJob.FingerprintKey, job.Fingerprint)], store.Path);
                var stale = next.Frames.Where(f => f.Value.Status == FrameStatus.Finished && f.Value.Version != job.Fingerprint).Select(f => f.Key).ToList();
                if (again && stale.Count > 0)
                {
                    next = next.WithFrames(stale.Select(f => new KeyValuePair<int, FrameEntry>(f, FrameEntry.Pending)));
                }

                return (next, (RenderJob.DeclaredFingerprint(file) ?? RenderJob.FingerprintOf(file, store.Path), job.Fingerprint, stale.Count, again ? stale.Count : 0));
            });
            TextWriter output = parse.InvocationConfiguration.Output;
            output.WriteLine(changes.Count == 0
                ? $"{store.Path}: its settings as they stand are the film's now (fingerprint {before} -> {after})"
                : $"{store.Path}: {string.Join(", ", changes.Select(c => c.Value is null ? c.Key + " removed" : c.Key + "=" + c.Value))} (fingerprint {before} -> {after}); running workers take it up at their next claim");
            output.WriteLine(outdated == 0 ? "no finished frame was made with other settings"
                : requeued > 0 ? $"{Words.Plural(requeued, "finished frame")} made with other settings returned to pending"
                : $"{Words.Plural(outdated, "finished frame")} {(outdated == 1 ? "was" : "were")} made with other settings (control status lists them; control reset --outdated, or control set --requeue, renders them again)");
            return GravirayCli.ExitOk;
        });
        return command;
    }

    private static Argument<FileInfo> ControlArgument() => new("CONTROL_FILE") { Description = "The control file." };

    private static Command Init()
    {
        Argument<FileInfo> control = ControlArgument();
        var generator = new Option<string>("--generator") { Description = "Line 1, the camera path: DefaultPath, Fixed (the camera of --set), 'Keyframes FILE.json' (a scene file beside the control file), or 'Namespace.Type, Assembly' (a generator in Assembly.dll beside it).", DefaultValueFactory = _ => "DefaultPath" };
        var output = new Option<string>("--output") { Description = "Output folder for the PNG frames, relative to the control file's folder.", DefaultValueFactory = _ => "frames" };
        var width = new Option<int>("--width") { Description = "Frame width.", DefaultValueFactory = _ => 1600 };
        var height = new Option<int>("--height") { Description = "Frame height.", DefaultValueFactory = _ => 1200 };
        var fps = new Option<double>("--fps") { Description = "Frames per second of the camera path.", DefaultValueFactory = _ => 25.0 };
        var quality = new Option<string>(Parameters.Quality.Flag) { Description = Parameters.Quality.Help, DefaultValueFactory = _ => QualityMode.High.ToString(), HelpName = Parameters.Quality.ValueName };
        var frames = new Option<string?>("--frames") { Description = "Frames to render, e.g. 0-99 or 0-5681:57 (default: the whole path).", HelpName = "LIST" };
        var set = new Option<string[]>("--set") { Description = "Scene settings key=value (" + string.Join(", ", Parameters.ControlFileKeys()) + "; see the README's parameter table); repeatable, in any order.", AllowMultipleArgumentsPerToken = true };
        var allowOutside = new Option<bool>("--allow-outside") { Description = "Let the file name an output folder or textures outside its own folder (workers then need render --allow-outside too)." };
        var command = new Command("init", "Write a new control file (never overwrites one).") { control, generator, output, width, height, fps, quality, frames, set, allowOutside };
        command.SetAction(parse =>
        {
            var request = new InitRequest(
                parse.GetValue(control)!,
                parse.GetValue(generator)!,
                parse.GetValue(output)!,
                parse.GetValue(width),
                parse.GetValue(height),
                parse.GetValue(fps),
                parse.GetValue(quality)!,
                parse.GetValue(frames),
                parse.GetValue(set) ?? [],
                parse.GetValue(allowOutside));
            return InitFilm(request, parse.InvocationConfiguration.Output);
        });
        return command;
    }

    /// <summary>What <c>control init</c> was asked for, as its options gave it.</summary>
    private sealed record InitRequest(FileInfo File, string Generator, string Output, int Width, int Height, double Fps, string Quality, string? Frames, string[] Settings, bool AllowOutside);

    /// <summary>
    /// <c>control init</c>'s stages: the options' own form, the frames of the path, then the file as it will be written,
    /// compiled by <see cref="RenderJob.Compile"/> like any control file (so init refuses exactly what a worker would),
    /// and written only if all of it holds.
    /// </summary>
    private static int InitFilm(InitRequest request, TextWriter output)
    {
        List<KeyValuePair<string, string>> settings = InitOptions(request);
        ISceneGenerator scene = InitGenerator(request);
        SortedSet<int> list = InitFrames(request, scene);
        string[] header = [request.Generator, request.Output, string.Create(CultureInfo.InvariantCulture, $"{request.Width} {request.Height}"), request.Fps.ToString("R", CultureInfo.InvariantCulture), InitQuality(request)];

        // The settings' fingerprint goes in as a setting of its own: a worker that finds the settings no longer
        // match it knows they were edited by hand, not through control set.
        string fingerprint = RenderJob.FingerprintOf(ControlFile.Create(header, settings, list), request.File.FullName);
        ControlFile content = ControlFile.Create(header, settings.Append(new(RenderJob.FingerprintKey, fingerprint)), list);
        RenderJob job = InitCompile(request, content);
        job.ValidateFrames(list);
        job.CheckInputs();

        if (request.File.Exists)
        {
            throw new UsageException($"{request.File.FullName} exists already; remove it or choose another name");
        }

        OutputFiles.Check("CONTROL_FILE", request.File);
        new ControlStore(request.File.FullName).Create(content);
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{request.File.FullName}: {Words.Plural(list.Count, "frame")} of {scene.Name} at {request.Fps} fps, {request.Width}x{request.Height} {job.Render.Quality}"));
        return GravirayCli.ExitOk;
    }

    /// <summary>
    /// The options' own form: --output and --fps, and the --set options as setting lines (each key=value, on one line,
    /// given once; what they mean is the compile's).
    /// </summary>
    private static List<KeyValuePair<string, string>> InitOptions(InitRequest request)
    {
        var settings = new List<KeyValuePair<string, string>>();
        var given = new HashSet<string>(StringComparer.Ordinal);
        foreach (string pair in request.Settings)
        {
            int equals = pair.IndexOf('=', StringComparison.Ordinal);
            if (equals <= 0)
            {
                throw new UsageException($"--set: expected key=value, not '{pair}'");
            }

            string key = pair[..equals].Trim(), value = pair[(equals + 1)..].Trim();
            if (!ControlFile.IsLineText(pair))
            {
                throw new UsageException($"--set {key}: a value cannot hold a line break or control character");
            }

            if (!given.Add(key))
            {
                throw new UsageException($"--set {key}: given twice");
            }

            settings.Add(new(key, value));
        }

        if (!ControlFile.IsLineText(request.Output) || request.Output.Trim().Length == 0)
        {
            throw new UsageException("--output: a folder name without line breaks or control characters");
        }

        if (!(request.Fps > 0 && request.Fps <= 1000))
        {
            throw new UsageException("--fps: must be a number of frames per second above 0 and at most 1000");
        }

        return settings;
    }

    /// <summary>The quality as line 5 writes it (its canonical name, however the option spelled it).</summary>
    private static string InitQuality(InitRequest request)
    {
        var values = new ParameterValues();
        return Parameters.Quality.TryApply(values, request.Quality) is string error
            ? throw new UsageException("--quality: " + error)
            : values.Render.Quality.ToString();
    }

    /// <summary>Line 1, resolved once here for the path's length (the compile resolves it again, among the same).</summary>
    private static ISceneGenerator InitGenerator(InitRequest request)
    {
        try
        {
            return GeneratorLine.Resolve(new ControlLine(1, request.Generator), request.File.FullName, request.File.DirectoryName ?? ".", request.AllowOutside);
        }
        catch (ControlFileException e)
        {
            throw new UsageException("--generator: " + (e.Detail ?? e.Message), e);
        }
    }

    /// <summary>The frames: --frames, else the whole path (which must end).</summary>
    private static SortedSet<int> InitFrames(InitRequest request, ISceneGenerator scene)
    {
        if (request.Frames is null)
        {
            int count = scene.FrameCount(request.Fps);
            return count <= FrameList.MaxFrames
                ? [.. Enumerable.Range(0, count)]
                : throw new UsageException($"--frames: the {scene.Name} path has no end (or more than {FrameList.MaxFrames} frames); say which frames, for example --frames 0-249");
        }

        return FrameList.TryParse(request.Frames, out SortedSet<int> list, out string? error) ? list : throw new UsageException("--frames: " + error);
    }

    /// <summary>
    /// The file as it will be written, read back and compiled: an error is the compile's, named by the option that gave
    /// its line (the header's options, or the --set of a setting), since the file does not exist yet.
    /// </summary>
    private static RenderJob InitCompile(InitRequest request, ControlFile content)
    {
        ControlFile written = ControlFile.Parse(content.Format(), request.File.FullName);
        try
        {
            return RenderJob.Compile(written, request.File.FullName, request.AllowOutside);
        }
        catch (ControlFileException e) when (e.Line > 0 && e.Detail is string detail)
        {
            string option = e.Line switch
            {
                1 => "--generator",
                2 => "--output",
                3 => "--width/--height",
                4 => "--fps",
                5 => "--quality",
                _ => written.Settings.FirstOrDefault(s => s.Line == e.Line) is { Key: not null } setting ? "--set " + setting.Key : "--set",
            };

            // The compile names the key at fault in front ("discInner: ..."); the option names it already.
            int colon = detail.IndexOf(": ", StringComparison.Ordinal);
            if (colon > 0 && Parameters.ByKey(detail[..colon]) is not null)
            {
                detail = detail[(colon + 2)..];
            }

            throw new UsageException($"{option}: {detail}", e);
        }
    }

    /// <summary>How many reads in a row <c>control status --watch</c> tries before it reports the file as bad.</summary>
    private const int WatchReadAttempts = 3;

    private static Command Status(Terminal terminal)
    {
        Argument<FileInfo> control = ControlArgument();
        var json = new Option<bool>("--json") { Description = "One JSON object (counts, processing and failed frames, ETA) instead of text: for scripts and dashboards." };
        var watch = new Option<double?>("--watch") { Description = "Show the status again every this many seconds until every frame is finished or failed (Ctrl+C stops).", HelpName = "SECONDS" };
        var workers = new Option<bool>("--workers") { Description = "Also a line a worker: frames finished, their mean time, what it holds now (and its lease), and when it last finished one." };
        var command = new Command("status", "Show pending, processing (with holder and lease), finished, failed and stale frames, and an ETA.") { control, json, watch, workers };
        command.SetAction(parse =>
        {
            TextWriter output = parse.InvocationConfiguration.Output;
            double? every = parse.GetValue(watch);
            if (every is double seconds && !(seconds >= 0.1 && seconds <= 86400))
            {
                throw new UsageException("--watch: must be from 0.1 to 86400 seconds");
            }

            var store = new ControlStore(parse.GetValue(control)!.FullName);
            int unreadable = 0;
            while (true)
            {
                ControlFile file;
                try
                {
                    file = store.Read();
                }
                catch (ControlFileException) when (every is double retry && ++unreadable < WatchReadAttempts)
                {
                    // Workers replace the file by renaming, but a person saving it in an editor writes it in place, so
                    // a watcher may catch it half written. It is read again; only a file that stays bad ends the watch.
                    System.Threading.Thread.Sleep(TimeSpan.FromSeconds(retry));
                    continue;
                }

                string? problem = null;
                IReadOnlyList<BrokenFrame> broken = [];
                List<int> outdated = [];
                bool edited = false;
                try
                {
                    // Counts are shown whatever the settings say (so a broken file can be seen and repaired), but a
                    // file no worker can render is not reported as fine.
                    RenderJob job = RenderJob.Compile(file, store.Path, allowOutside: true);
                    job.CheckInputs();
                    broken = BrokenFrames(job, file);
                    outdated = file.Frames.Where(f => Outdated(f.Value, job.Fingerprint)).Select(f => f.Key).ToList();
                    edited = RenderJob.DeclaredFingerprint(file) is string declared && declared != job.Fingerprint;
                }
                catch (ControlFileException e)
                {
                    problem = e.Message;
                }

                if (problem is null)
                {
                    unreadable = 0;
                }

                StatusReport report = StatusReport.Of(store, file, DateTimeOffset.UtcNow, problem, broken) with { Outdated = outdated, EditedByHand = edited };
                if (every is not null && terminal.Interactive && !parse.GetValue(json))
                {
                    output.Write("\u001b[H\u001b[2J"); // redraw in place on a terminal
                }

                output.WriteLine(parse.GetValue(json) ? report.ToJson() : report.ToText());
                if (parse.GetValue(workers) && !parse.GetValue(json))
                {
                    output.WriteLine(WorkerTable(file, DateTimeOffset.UtcNow));
                }
                output.Flush();
                if (problem is not null)
                {
                    parse.InvocationConfiguration.Error.WriteLine("error: workers will refuse this file: " + problem);
                    if (every is not double again || ++unreadable >= WatchReadAttempts)
                    {
                        return GravirayCli.ExitBadInput;
                    }

                    System.Threading.Thread.Sleep(TimeSpan.FromSeconds(again));
                    continue;
                }

                if (every is not double wait || report.Left == 0)
                {
                    return GravirayCli.ExitOk;
                }

                System.Threading.Thread.Sleep(TimeSpan.FromSeconds(wait));
            }
        });
        return command;
    }

    /// <summary>What <c>control status</c> shows, as text or JSON.</summary>
    private sealed record StatusReport(
        string Path,
        int Frames,
        int Pending,
        int Finished,
        IReadOnlyList<(int Frame, FrameEntry Entry, bool Stale)> Processing,
        IReadOnlyList<(int Frame, FrameEntry Entry)> Failed,
        IReadOnlyList<BrokenFrame> Broken,
        double? EtaSeconds,
        double? SecondsPerFrame,
        string EtaText,
        string? Problem,
        DateTimeOffset Now)
    {
        public int Left => Pending + Processing.Count;

        public List<int> Outdated { get; init; } = [];

        public bool EditedByHand { get; init; }

        public static StatusReport Of(ControlStore store, ControlFile file, DateTimeOffset now, string? problem, IReadOnlyList<BrokenFrame> broken)
        {
            int pending = file.Frames.Count(f => f.Value.Status == FrameStatus.Pending);
            int finished = file.Frames.Count(f => f.Value.Status == FrameStatus.Finished);
            var processing = file.Frames.Where(f => f.Value.Status == FrameStatus.Processing).Select(f => (f.Key, f.Value, f.Value.IsStale(now))).ToList();
            var failed = file.Frames.Where(f => f.Value.Status == FrameStatus.Failed).Select(f => (f.Key, f.Value)).ToList();
            (string text, double? eta, double? perFrame) = Eta(store, file, finished, pending + processing.Count);
            return new StatusReport(store.Path, file.Frames.Count, pending, finished - broken.Count, processing, failed, broken, eta, perFrame, text, problem, now);
        }

        public string ToText()
        {
            var text = new System.Text.StringBuilder();
            text.Append(CultureInfo.InvariantCulture, $"{Path}: {Words.Plural(Frames, "frame")}: {Pending} pending, {Processing.Count} processing ({Processing.Count(p => p.Stale)} stale), {Finished} finished, {Failed.Count} failed").Append('\n');
            if (EditedByHand)
            {
                text.Append("  its settings or scene file were edited by hand since control set wrote them: control set FILE accepts them (running workers stop at their next claim until then)").Append('\n');
            }

            if (Outdated.Count > 0)
            {
                text.Append(CultureInfo.InvariantCulture, $"  {Words.Plural(Outdated.Count, "finished frame")} made with other settings than the file's (control reset --outdated renders them again): {string.Join(", ", Outdated.Take(20))}{(Outdated.Count > 20 ? " ..." : string.Empty)}").Append('\n');
            }

            if (Broken.Count > 0)
            {
                text.Append(CultureInfo.InvariantCulture, $"  {Words.Plural(Broken.Count, "frame")} marked finished {(Broken.Count == 1 ? "has" : "have")} no whole PNG of the film's size (control reset --broken returns them to pending):").Append('\n');
                foreach (BrokenFrame b in Broken.Take(20))
                {
                    text.Append(CultureInfo.InvariantCulture, $"  frame {b.Frame}: {b.Png} {b.Problem}").Append('\n');
                }

                if (Broken.Count > 20)
                {
                    text.Append(CultureInfo.InvariantCulture, $"  and {Broken.Count - 20} more").Append('\n');
                }
            }

            foreach ((int frame, FrameEntry entry) in Failed)
            {
                text.Append(CultureInfo.InvariantCulture, $"  frame {frame}: failed on {entry.Holder} at {entry.At?.UtcDateTime:yyyy-MM-dd'T'HH:mm:ss'Z'}: {entry.Reason} (control reset --failed returns it)").Append('\n');
            }

            foreach ((int frame, FrameEntry entry, bool _) in Processing)
            {
                string lease = entry.LeaseExpiry is DateTimeOffset expiry
                    ? (expiry <= Now ? string.Create(CultureInfo.InvariantCulture, $"lease lapsed {(Now - expiry).TotalSeconds:F0} s ago (stale)") : string.Create(CultureInfo.InvariantCulture, $"lease until {expiry.UtcDateTime:yyyy-MM-dd'T'HH:mm:ss'Z'}"))
                    : "no lease (a 2015 claim: reset it by hand)";
                text.Append(CultureInfo.InvariantCulture, $"  frame {frame}: {entry.Holder ?? "unknown worker"}, {lease}").Append('\n');
            }

            return text.Append("ETA: ").Append(Broken.Count > 0 && Left == 0 ? "not done: the broken frames above must be rendered again" : EtaText).ToString();
        }

        public string ToJson()
        {
            using var buffer = new MemoryStream();
            using (var json = new System.Text.Json.Utf8JsonWriter(buffer))
            {
                json.WriteStartObject();
                json.WriteString("path", Path);
                json.WriteString("time", Now.UtcDateTime);
                json.WriteNumber("frames", Frames);
                json.WriteNumber("pending", Pending);
                json.WriteNumber("processing", Processing.Count);
                json.WriteNumber("stale", Processing.Count(p => p.Stale));
                json.WriteNumber("finished", Finished);
                json.WriteNumber("failed", Failed.Count);
                json.WriteNumber("broken", Broken.Count);
                json.WriteNumber("outdated", Outdated.Count);
                json.WriteBoolean("editedByHand", EditedByHand);
                json.WriteStartArray("processingFrames");
                foreach ((int frame, FrameEntry entry, bool stale) in Processing)
                {
                    json.WriteStartObject();
                    json.WriteNumber("frame", frame);
                    WriteOrNull(json, "worker", entry.Holder);
                    if (entry.LeaseExpiry is DateTimeOffset expiry)
                    {
                        json.WriteString("leaseExpiry", expiry.UtcDateTime);
                    }
                    else
                    {
                        json.WriteNull("leaseExpiry");
                    }

                    json.WriteBoolean("stale", stale);
                    json.WriteEndObject();
                }

                json.WriteEndArray();
                json.WriteStartArray("failedFrames");
                foreach ((int frame, FrameEntry entry) in Failed)
                {
                    json.WriteStartObject();
                    json.WriteNumber("frame", frame);
                    WriteOrNull(json, "worker", entry.Holder);
                    json.WriteString("at", (entry.At ?? DateTimeOffset.UnixEpoch).UtcDateTime);
                    WriteOrNull(json, "reason", entry.Reason);
                    json.WriteEndObject();
                }

                json.WriteEndArray();
                json.WriteStartArray("brokenFrames");
                foreach (BrokenFrame b in Broken)
                {
                    json.WriteStartObject();
                    json.WriteNumber("frame", b.Frame);
                    json.WriteString("png", b.Png);
                    json.WriteString("problem", b.Problem);
                    json.WriteEndObject();
                }

                json.WriteEndArray();
                if (EtaSeconds is double eta)
                {
                    json.WriteNumber("etaSeconds", Math.Round(eta, 1));
                    json.WriteNumber("secondsPerFrame", Math.Round(SecondsPerFrame ?? 0, 3));
                }
                else
                {
                    json.WriteNull("etaSeconds");
                    json.WriteNull("secondsPerFrame");
                }

                WriteOrNull(json, "problem", Problem);
                json.WriteEndObject();
            }

            return System.Text.Encoding.UTF8.GetString(buffer.ToArray());
        }

        private static void WriteOrNull(System.Text.Json.Utf8JsonWriter json, string name, string? value)
        {
            if (value is null)
            {
                json.WriteNull(name);
            }
            else
            {
                json.WriteString(name, value);
            }
        }
    }

    /// <summary>From the finished frames' PNG times: the rate at which frames appeared, over what is left.</summary>
    private static (string Text, double? Seconds, double? PerFrame) Eta(ControlStore store, ControlFile file, int finished, int left)
    {
        if (left == 0)
        {
            return ("done", 0, null);
        }

        string folder = Path.GetFullPath(Path.Combine(store.Folder, file.Header[1].Text));
        // The file's naming as the job reads it (a wrong value is status's own error elsewhere; here it is the default).
        var values = new ParameterValues();
        foreach (ControlSetting setting in file.Settings.Where(x => x.Key == Parameters.FrameNames.Key))
        {
            Parameters.FrameNames.TryApply(values, setting.Value);
        }

        FrameNaming naming = values.FrameNames;
        DateTime[] times = file.Frames.Where(f => f.Value.Status == FrameStatus.Finished)
            .Select(f => RenderJob.FramePath(folder, f.Key, naming))
            .Where(File.Exists)
            .Select(File.GetLastWriteTimeUtc)
            .Order()
            .ToArray();
        if (finished < 2 || times.Length < 2 || times[^1] <= times[0])
        {
            return ("unknown until two frames are finished", null, null);
        }

        double perFrame = (times[^1] - times[0]).TotalSeconds / (times.Length - 1);
        TimeSpan eta = TimeSpan.FromSeconds(perFrame * left);
        return (string.Create(CultureInfo.InvariantCulture, $"{LongTask.Eta(eta)} at the recent rate of one frame every {perFrame:F1} s"), eta.TotalSeconds, perFrame);
    }

    private static Command Reset()
    {
        Argument<FileInfo> control = ControlArgument();
        var frames = new Option<string?>("--frames") { Description = "Return these frames to pending (any state), e.g. 10-20.", HelpName = "LIST" };
        var stale = new Option<bool>("--stale") { Description = "Return every processing frame whose lease has lapsed to pending." };
        var failedOption = new Option<bool>("--failed") { Description = "Return every failed frame to pending (once its cause is fixed)." };
        var brokenOption = new Option<bool>("--broken") { Description = "Return every finished frame whose PNG is missing or is not a whole PNG of the film's size (as control status lists them) to pending." };
        var outdatedOption = new Option<bool>("--outdated") { Description = "Return every finished frame made with other settings than the file's (as control status lists them) to pending." };
        var command = new Command("reset", "Return chosen, stale, failed, broken or outdated frames to pending.") { control, frames, stale, failedOption, brokenOption, outdatedOption };
        command.SetAction(parse =>
        {
            string? list = parse.GetValue(frames);
            bool staleOnly = parse.GetValue(stale), failedOnly = parse.GetValue(failedOption), brokenOnly = parse.GetValue(brokenOption), outdatedOnly = parse.GetValue(outdatedOption);
            if ((list is not null ? 1 : 0) + (staleOnly ? 1 : 0) + (failedOnly ? 1 : 0) + (brokenOnly ? 1 : 0) + (outdatedOnly ? 1 : 0) != 1)
            {
                throw new UsageException("give one of --frames LIST, --stale, --failed, --broken or --outdated");
            }

            SortedSet<int>? chosen = null;
            if (list is not null && !FrameList.TryParse(list, out chosen, out string? error))
            {
                throw new UsageException("--frames: " + error);
            }

            var store = new ControlStore(parse.GetValue(control)!.FullName);
            ControlFile read = Read(store);
            RenderJob? job = null;
            if (brokenOnly || outdatedOnly)
            {
                try
                {
                    job = RenderJob.Compile(read, store.Path, allowOutside: true);
                }
                catch (ControlFileException e)
                {
                    throw new UsageException($"--broken: the frames' size and folder come from the file's settings: {e.Message}", e);
                }
            }

            DateTimeOffset now = DateTimeOffset.UtcNow;
            int count = store.Update(file =>
            {
                // One pass and one copy: linear in the frames, however many are reset. Broken frames are judged
                // under the lock, so a frame finished again meanwhile is not reset.
                var broken = job is null ? null
                    : outdatedOnly ? file.Frames.Where(f => Outdated(f.Value, RenderJob.FingerprintOf(file, store.Path))).Select(f => f.Key).ToHashSet()
                    : BrokenFrames(job, file).Select(b => b.Frame).ToHashSet();
                var changes = new List<KeyValuePair<int, FrameEntry>>();
                foreach ((int frame, FrameEntry entry) in file.Frames)
                {
                    bool pick = chosen is not null ? chosen.Contains(frame)
                        : broken is not null ? broken.Contains(frame)
                        : failedOnly ? entry.Status == FrameStatus.Failed : entry.IsStale(now);
                    if (pick && entry.Status != FrameStatus.Pending)
                    {
                        changes.Add(new(frame, FrameEntry.Pending));
                    }
                }

                return (changes.Count > 0 ? file.WithFrames(changes) : null, changes.Count);
            });
            parse.InvocationConfiguration.Output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{Words.Plural(count, "frame")} returned to pending"));
            return GravirayCli.ExitOk;
        });
        return command;
    }

    /// <summary>Per worker, from the frame lines: frames finished, their mean time, frames held now, last seen.</summary>
    private static string WorkerTable(ControlFile file, DateTimeOffset now)
    {
        var rows = file.Frames.Values.Where(e => e.Holder is not null && e.Status is FrameStatus.Finished or FrameStatus.Processing)
            .GroupBy(e => e.Holder!)
            .Select(g => (
                Worker: g.Key,
                Done: g.Count(e => e.Status == FrameStatus.Finished),
                Mean: g.Where(e => e.Took is not null).Select(e => e.Took!.Value.TotalSeconds).DefaultIfEmpty(double.NaN).Average(),
                Holding: g.Where(e => e.Status == FrameStatus.Processing).Select(e => e.IsStale(now) ? "stale" : "live").ToList(),
                Lease: g.Where(e => e.Status == FrameStatus.Processing).Select(e => e.LeaseExpiry).Max(),
                Last: g.Where(e => e.Status == FrameStatus.Finished).Select(e => e.At).Max()))
            .OrderByDescending(r => r.Last)
            .ToList();
        if (rows.Count == 0)
        {
            return "workers: none has finished or holds a frame yet";
        }

        var text = new System.Text.StringBuilder("workers:\n");
        foreach (var r in rows)
        {
            string mean = double.IsNaN(r.Mean) ? "-" : string.Create(CultureInfo.InvariantCulture, $"{r.Mean:F2} s a frame");
            string holding = r.Holding.Count == 0 ? "holds nothing"
                : $"holds {Words.Plural(r.Holding.Count, "frame")} ({string.Join(", ", r.Holding.Distinct())}{(r.Lease is DateTimeOffset lease ? ", lease until " + lease.UtcDateTime.ToString("yyyy-MM-dd'T'HH:mm:ss'Z'", CultureInfo.InvariantCulture) : string.Empty)})";
            string last = r.Last is DateTimeOffset at ? "last finished " + at.UtcDateTime.ToString("yyyy-MM-dd'T'HH:mm:ss'Z'", CultureInfo.InvariantCulture) : "none finished";
            text.Append(CultureInfo.InvariantCulture, $"  {r.Worker}: {Words.Plural(r.Done, "frame")} finished, {mean}, {holding}, {last}").Append('\n');
        }

        return text.ToString().TrimEnd('\n');
    }

    /// <summary>Whether a finished frame was made with other settings than <paramref name="fingerprint"/> (unknown: no).</summary>
    private static bool Outdated(FrameEntry entry, string fingerprint) =>
        entry.Status == FrameStatus.Finished && entry.Version is string version && version != fingerprint;

    /// <summary>The finished frames whose PNG is missing or no whole PNG of the film's size (its two ends only).</summary>
    private static List<BrokenFrame> BrokenFrames(RenderJob job, ControlFile file) =>
        file.Frames.Where(f => f.Value.Status == FrameStatus.Finished)
            .Select(f => (Frame: f.Key, Png: job.FramePath(f.Key)))
            .Select(f => PngCheck.Problem(f.Png, job.Render.Width, job.Render.Height) is string problem ? new BrokenFrame(f.Frame, f.Png, problem) : null)
            .OfType<BrokenFrame>()
            .ToList();

    private static ControlFile Read(ControlStore store)
    {
        return store.Read();
    }
}
