using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using System.Text;

namespace GraviRayTrace.Queue;

/// <summary>A frame's state in the control file (the 2015 codes).</summary>
public enum FrameStatus
{
    /// <summary>Not rendered yet.</summary>
    Pending = 1,

    /// <summary>Claimed by a worker.</summary>
    Processing = 2,

    /// <summary>Its PNG is written in full.</summary>
    Finished = 3,

    /// <summary>
    /// It cannot be rendered as the files stand (a folder where its PNG goes, say): no worker takes it again until
    /// <c>control reset</c> returns it to pending. Not a 2015 code: a 2015 reader skips it as not pending.
    /// </summary>
    Failed = 4,
}

/// <summary>
/// One frame line: <c>{frame} {status}</c>; <c>{frame} 2 {worker} {lease expiry}</c> while claimed;
/// <c>{frame} 3 {worker} {time} {seconds}s</c> once finished (a 2015 reader reads the first two fields);
/// <c>{frame} 4 {worker} {time} {reason}</c> when it failed.
/// </summary>
/// <param name="Status">The state.</param>
/// <param name="Holder">The worker holding it (processing; null in a 2015 file), that finished it or that failed it.</param>
/// <param name="LeaseExpiry">When the claim lapses (processing only; null in a 2015 file: such a claim never lapses by itself).</param>
/// <param name="At">When it was finished or failed (null in a 2015 file).</param>
/// <param name="Reason">Why it failed (failed only): one line of text.</param>
/// <param name="Took">How long its processing took (finished only; null in a 2015 file).</param>
/// <param name="Failures">How many tries the frame has had that did not finish: renders that threw, and (on a claim)
/// holders that vanished with their lease: <c>{frame} 1 {worker} {time} {n}x {reason}</c> when pending,
/// <c>{frame} 2 {worker} {lease expiry} {n}x</c> while claimed again.</param>
/// <param name="Version">The fingerprint of the settings a finished frame was made with (finished only, when known):
/// <c>{frame} 3 {worker} {time} {seconds}s {version}</c>.</param>
public readonly record struct FrameEntry(FrameStatus Status, string? Holder = null, DateTimeOffset? LeaseExpiry = null, DateTimeOffset? At = null, string? Reason = null, TimeSpan? Took = null, int Failures = 0, string? Version = null)
{
    /// <summary>A pending frame whose render threw, with the count so far and the last error (made one line).</summary>
    /// <param name="worker">The worker it threw on.</param>
    /// <param name="at">When.</param>
    /// <param name="failures">How many times it has thrown.</param>
    /// <param name="reason">The last error.</param>
    /// <returns>The entry.</returns>
    public static FrameEntry Retry(string worker, DateTimeOffset at, int failures, string reason) =>
        Failure(worker, at, reason) with { Status = FrameStatus.Pending, Failures = failures };

    /// <summary>A finished frame with who finished it, when, and how long it took (to the millisecond the file keeps).</summary>
    /// <param name="worker">The worker.</param>
    /// <param name="at">When.</param>
    /// <param name="took">How long its processing took.</param>
    /// <returns>The entry.</returns>
    public static FrameEntry Done(string worker, DateTimeOffset at, TimeSpan took) => new(
        FrameStatus.Finished,
        worker,
        null,
        new DateTimeOffset(at.UtcTicks - (at.UtcTicks % TimeSpan.TicksPerMillisecond), TimeSpan.Zero),
        null,
        TimeSpan.FromMilliseconds(Math.Round(Math.Max(0, took.TotalMilliseconds))));

    /// <summary>Gets a pending frame.</summary>
    public static FrameEntry Pending => new(FrameStatus.Pending);

    /// <summary>A failed frame, its reason made one line (control characters become spaces, runs of them one).</summary>
    /// <param name="worker">The worker that failed it.</param>
    /// <param name="at">When.</param>
    /// <param name="reason">Why.</param>
    /// <returns>The entry.</returns>
    public static FrameEntry Failure(string worker, DateTimeOffset at, string reason)
    {
        string line = string.Join(' ', (reason ?? string.Empty).Split((char[]?)null, StringSplitOptions.RemoveEmptyEntries)
            .Select(w => new string(w.Select(c => char.IsControl(c) ? ' ' : c).ToArray()).Trim()).Where(w => w.Length > 0));
        at = new DateTimeOffset(at.UtcTicks - (at.UtcTicks % TimeSpan.TicksPerMillisecond), TimeSpan.Zero);
        return new FrameEntry(FrameStatus.Failed, worker, null, at, line.Length > 0 ? line : "unknown");
    }

    /// <summary>Whether a processing frame's lease has lapsed at <paramref name="now"/>.</summary>
    /// <param name="now">The time.</param>
    /// <returns>True when another worker may take it.</returns>
    public bool IsStale(DateTimeOffset now) => Status == FrameStatus.Processing && LeaseExpiry is DateTimeOffset expiry && expiry <= now;
}

/// <summary>A control file that cannot be read: names the file, the line and what was expected.</summary>
public sealed class ControlFileException : Exception
{
    /// <summary>Creates the exception.</summary>
    public ControlFileException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public ControlFileException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public ControlFileException(string message, Exception innerException)
        : base(message, innerException)
    {
    }

    private ControlFileException(string message, int line, string detail)
        : base(message)
    {
        Line = line;
        Detail = detail;
    }

    /// <summary>Gets the 1-based line at fault (0: the file as a whole, or not known).</summary>
    public int Line { get; }

    /// <summary>Gets what is wrong on <see cref="Line"/>, without the file and line in front (for a caller that names the option instead).</summary>
    public string? Detail { get; }

    /// <summary>Creates the exception for a line.</summary>
    /// <param name="path">The file.</param>
    /// <param name="line">1-based line number.</param>
    /// <param name="message">What was expected.</param>
    /// <returns>The exception.</returns>
    public static ControlFileException At(string path, int line, string message) => new($"{path}:{line}: {message}", line, message);
}

/// <summary>A line of a control file that the queue carries but does not interpret.</summary>
/// <param name="Line">Its 1-based line number in the file it was read from (0 for one made in code).</param>
/// <param name="Text">Its text, trimmed.</param>
public readonly record struct ControlLine(int Line, string Text);

/// <summary>A <c>key=value</c> setting line, carried as text: what it means is the job's business, not the queue's.</summary>
/// <param name="Line">Its 1-based line number (0 for one made in code).</param>
/// <param name="Key">The key, trimmed.</param>
/// <param name="Value">The value, trimmed.</param>
public readonly record struct ControlSetting(int Line, string Key, string Value);

/// <summary>
/// The control file shared by every worker. The 2015 format, readable as it is: five header lines (the 2015
/// program's generator, output folder, <c>width height</c>, frames per second and quality), then frame lines
/// <c>{frame} {status}</c> (1 pending, 2 processing, 3 finished). Extensions every worker honours: settings as
/// <c>key=value</c> lines after the header, and a processing line <c>{frame} 2 {worker} {lease expiry, UTC ISO 8601}</c>.
/// A UTF-8 byte-order mark is optional, line ends LF or CRLF, blank lines and lines starting with # are ignored.
/// </summary>
/// <remarks>
/// The queue knows frames and leases only: the header and settings are kept as text with their line numbers and
/// given meaning by the job that renders them (<c>Jobs.RenderJob</c>), so this layer has no idea what a frame is
/// made of.
/// </remarks>
public sealed record ControlFile
{
    /// <summary>The number of header lines.</summary>
    public const int HeaderLines = 5;

    /// <summary>Gets the five header lines.</summary>
    public required IReadOnlyList<ControlLine> Header { get; init; }

    /// <summary>Gets the key=value settings, in file order.</summary>
    public IReadOnlyList<ControlSetting> Settings { get; init; } = [];

    /// <summary>Gets the frames by number.</summary>
    public IReadOnlyDictionary<int, FrameEntry> Frames { get; init; } = new SortedDictionary<int, FrameEntry>();

    /// <summary>Gets a value indicating whether the text read ended inside a line (no line end after its last line).</summary>
    public bool EndsInsideALine => Original is Layout layout && layout.Raw.Length > 0 && layout.Raw[^1].TrimEnd('\r').Trim().Length > 0;

    /// <summary>Gets the text as it was read, so <see cref="Format"/> changes only the frame lines that changed.</summary>
    private Layout? Original { get; init; }

    /// <summary>A control file from header texts, settings and frames (for <c>control init</c> and tests).</summary>
    /// <param name="header">The five header lines' texts.</param>
    /// <param name="settings">key=value settings.</param>
    /// <param name="frames">The frames.</param>
    /// <returns>The file.</returns>
    public static ControlFile Create(IReadOnlyList<string> header, IEnumerable<KeyValuePair<string, string>> settings, IEnumerable<int> frames)
    {
        ArgumentNullException.ThrowIfNull(header);
        if (header.Count != HeaderLines)
        {
            throw new ArgumentException($"a control file has {HeaderLines} header lines", nameof(header));
        }

        foreach (string text in header.Concat(settings.SelectMany(kv => new[] { kv.Key, kv.Value })))
        {
            if (!IsLineText(text))
            {
                throw new ArgumentException($"a control file's line cannot hold a line break or control character: '{text}'", nameof(header));
            }
        }

        return new ControlFile
        {
            Header = header.Select(h => new ControlLine(0, h)).ToArray(),
            Settings = settings.Select(kv => new ControlSetting(0, kv.Key, kv.Value)).ToArray(),
            Frames = new SortedDictionary<int, FrameEntry>(frames.ToDictionary(f => f, _ => FrameEntry.Pending)),
        };
    }

    /// <summary>Parses a control file's text.</summary>
    /// <param name="text">The content.</param>
    /// <param name="path">The file, for messages.</param>
    /// <returns>The control file.</returns>
    /// <exception cref="ControlFileException">A line is not what was expected.</exception>
    public static ControlFile Parse(string text, string path)
    {
        ArgumentNullException.ThrowIfNull(text);
        bool bom = text.Length > 0 && text[0] == '\uFEFF';
        if (bom)
        {
            text = text[1..];
        }

        // Raw lines keep their own '\r', so a rewrite reproduces LF, CRLF or a mix exactly.
        string[] raw = text.Split('\n');
        string[] lines = raw.Select(l => l.EndsWith('\r') ? l[..^1] : l).ToArray();
        var frameAt = new Dictionary<int, int>();
        var header = new List<ControlLine>();
        int i = 0;
        for (; i < lines.Length && header.Count < HeaderLines; i++)
        {
            string line = lines[i].Trim();
            if (line.Length > 0 && line[0] != '#')
            {
                header.Add(new ControlLine(i + 1, line));
            }
        }

        if (header.Count < HeaderLines)
        {
            throw ControlFileException.At(path, i, "expected 5 header lines: generator, output folder, 'width height', frames per second, quality");
        }

        var settings = new List<ControlSetting>();
        var frames = new SortedDictionary<int, FrameEntry>();
        for (; i < lines.Length; i++)
        {
            string line = lines[i].Trim();
            int number = i + 1;
            if (line.Length == 0 || line[0] == '#')
            {
                continue;
            }

            // A setting is `identifier=value`; anything else (a frame line whose worker name holds '=', say) is a frame
            // line, so every line the writer writes reads back as what it was.
            int equals = line.IndexOf('=', StringComparison.Ordinal);
            if (equals > 0 && IsKey(line.AsSpan(0, equals).Trim()))
            {
                if (frames.Count > 0)
                {
                    throw ControlFileException.At(path, number, "settings must come before the frame lines");
                }

                settings.Add(new ControlSetting(number, line[..equals].Trim(), line[(equals + 1)..].Trim()));
                continue;
            }

            (int frame, FrameEntry entry) = ParseFrame(line, path, number);
            if (!frames.TryAdd(frame, entry))
            {
                throw ControlFileException.At(path, number, $"frame {frame} is listed twice");
            }

            frameAt[i] = frame;
        }

        var original = new Layout(bom, raw, frameAt, new Dictionary<int, FrameEntry>(frames), text.Contains("\r\n", StringComparison.Ordinal) ? "\r" : string.Empty);
        return new ControlFile { Header = header, Settings = settings, Frames = frames, Original = original };
    }

    /// <summary>
    /// The file's text. A file that was read keeps every line as it was (comments, blank lines, line ends,
    /// byte-order mark) but for the frame lines whose entry changed; new frames follow the last frame line. A file
    /// made in code is written in the plain form: LF line ends, no byte-order mark.
    /// </summary>
    /// <returns>The text.</returns>
    public string Format()
    {
        if (Original is Layout layout)
        {
            return FormatOver(layout);
        }

        var text = new StringBuilder();
        foreach (ControlLine line in Header)
        {
            text.Append(line.Text).Append('\n');
        }

        foreach (ControlSetting setting in Settings)
        {
            text.Append(setting.Key).Append('=').Append(setting.Value).Append('\n');
        }

        foreach ((int frame, FrameEntry entry) in Frames)
        {
            AppendFrame(text, frame, entry);
            text.Append('\n');
        }

        return text.ToString();
    }

    private static void AppendFrame(StringBuilder text, int frame, FrameEntry entry)
    {
        text.Append(frame.ToString(CultureInfo.InvariantCulture)).Append(' ').Append((int)entry.Status);
        if (entry.Status == FrameStatus.Processing && entry.Holder is not null)
        {
            text.Append(' ').Append(entry.Holder);
            if (entry.LeaseExpiry is DateTimeOffset expiry)
            {
                text.Append(' ').Append(Time(expiry));
                if (entry.Failures > 0)
                {
                    // Tries before this claim (renders that threw, holders that vanished): `{frame} 2 {worker} {lease} {n}x`.
                    text.Append(' ').Append(entry.Failures.ToString(CultureInfo.InvariantCulture)).Append('x');
                }
            }
        }
        else if (entry.Status == FrameStatus.Finished && entry.Holder is not null && entry.At is DateTimeOffset at && entry.Took is TimeSpan took)
        {
            text.Append(' ').Append(entry.Holder).Append(' ').Append(Time(at)).Append(' ')
                .Append((took.TotalMilliseconds / 1000).ToString("0.###", CultureInfo.InvariantCulture)).Append('s');
            if (entry.Version is string version && IsVersion(version))
            {
                text.Append(' ').Append(version);
            }
        }
        else if (entry.Status == FrameStatus.Pending && entry.Failures > 0)
        {
            FrameEntry line = FrameEntry.Retry(entry.Holder ?? "unknown", entry.At ?? DateTimeOffset.UnixEpoch, entry.Failures, entry.Reason ?? "unknown");
            text.Append(' ').Append(line.Holder).Append(' ').Append(Time(line.At!.Value)).Append(' ')
                .Append(line.Failures.ToString(CultureInfo.InvariantCulture)).Append("x ").Append(line.Reason);
        }
        else if (entry.Status == FrameStatus.Failed)
        {
            // Made one line here too, for an entry built without Failure: the file must read back as written.
            FrameEntry line = FrameEntry.Failure(entry.Holder ?? "unknown", entry.At ?? DateTimeOffset.UnixEpoch, entry.Reason ?? "unknown");
            text.Append(' ').Append(line.Holder).Append(' ').Append(Time(line.At!.Value)).Append(' ').Append(line.Reason);
        }
    }

    private static string Time(DateTimeOffset time) => time.UtcDateTime.ToString("yyyy-MM-dd'T'HH:mm:ss.fff'Z'", CultureInfo.InvariantCulture);

    /// <summary>The original text with changed frame lines replaced and new frames after the last frame line: linear.</summary>
    private string FormatOver(Layout layout)
    {
        int lastFrameLine = layout.FrameAt.Count > 0 ? layout.FrameAt.Keys.Max() : -1;
        int insertAfter = lastFrameLine >= 0 ? lastFrameLine : LastContentLine(layout.Raw);
        var lines = new List<string>(layout.Raw.Length + 8);
        var line = new StringBuilder();
        for (int i = 0; i < layout.Raw.Length; i++)
        {
            string raw = layout.Raw[i];
            if (!layout.FrameAt.TryGetValue(i, out int frame))
            {
                lines.Add(raw);
            }
            else if (Frames.TryGetValue(frame, out FrameEntry entry))
            {
                // An unchanged frame line keeps its bytes; a changed one keeps its line end.
                lines.Add(entry == layout.Entries[frame] ? raw : Frame(line, frame, entry, raw.EndsWith('\r') ? "\r" : string.Empty));
            }

            if (i == insertAfter)
            {
                foreach ((int added, FrameEntry entry) in Frames)
                {
                    if (!layout.Entries.ContainsKey(added))
                    {
                        lines.Add(Frame(line, added, entry, layout.CarriageReturn));
                    }
                }
            }
        }

        // A file whose last line had no line end gets one: what workers write always ends a line, so a read that
        // ends inside one is a save in progress (ControlStore waits for it), never a version of theirs.
        string joined = string.Join('\n', lines);
        if (joined.Length > 0 && !joined.EndsWith('\n'))
        {
            joined += (joined.EndsWith('\r') ? string.Empty : layout.CarriageReturn) + "\n";
        }

        return (layout.Bom ? "\uFEFF" : string.Empty) + joined;

        static string Frame(StringBuilder line, int frame, FrameEntry entry, string end)
        {
            line.Clear();
            AppendFrame(line, frame, entry);
            return line.Append(end).ToString();
        }
    }

    private static int LastContentLine(string[] raw)
    {
        for (int i = raw.Length - 1; i >= 0; i--)
        {
            if (raw[i].TrimEnd('\r').Length > 0)
            {
                return i;
            }
        }

        return raw.Length - 1;
    }

    /// <summary>Whether text is a settings fingerprint as finished lines carry it: 1 to 32 lower-case hex digits.</summary>
    /// <param name="text">The text.</param>
    /// <returns>True when it is.</returns>
    public static bool IsVersion(string text) => text is { Length: > 0 and <= 32 } && text.All(c => char.IsAsciiDigit(c) || c is >= 'a' and <= 'f');

    /// <summary>
    /// The same file with settings given, changed or removed (a null value removes the line): a changed setting keeps
    /// its line, a new one follows the last setting (or the header); every other line keeps its bytes.
    /// </summary>
    /// <param name="changes">Keys and their new values.</param>
    /// <param name="path">The file, for messages.</param>
    /// <returns>The new file.</returns>
    public ControlFile WithSettings(IEnumerable<KeyValuePair<string, string?>> changes, string path)
    {
        ArgumentNullException.ThrowIfNull(changes);
        string text = Format();
        bool bom = text.Length > 0 && text[0] == '\uFEFF';
        ControlFile now = Parse(text, path);
        var raw = new List<string?>((bom ? text[1..] : text).Split('\n'));
        string cr = raw.Count > 0 && raw[0]!.EndsWith('\r') ? "\r" : string.Empty;
        int insertAt = now.Settings.Count > 0 ? now.Settings.Max(s => s.Line) : now.Header[^1].Line;
        var added = new List<string?>();
        foreach ((string key, string? value) in changes)
        {
            if (!IsKey(key) || (value is not null && !IsLineText(value)))
            {
                throw new ArgumentException($"not a setting: '{key}={value}'", nameof(changes));
            }

            if (now.Settings.Any(s => s.Key == key))
            {
                int index = now.Settings.First(s => s.Key == key).Line - 1;
                string end = raw[index]!.EndsWith('\r') ? "\r" : string.Empty;
                raw[index] = value is null ? null : key + "=" + value + end; // null: the line goes
            }
            else if (value is not null)
            {
                added.Add(key + "=" + value + cr);
            }
        }

        raw.InsertRange(insertAt, added);
        string result = string.Join('\n', raw.Where(l => l is not null));
        return Parse((bom ? "\uFEFF" : string.Empty) + result, path);
    }

    /// <summary>The same file with many frames' entries replaced, in one copy (linear in the file's frames).</summary>
    /// <param name="changes">The frames and their new entries.</param>
    /// <returns>The new file.</returns>
    public ControlFile WithFrames(IEnumerable<KeyValuePair<int, FrameEntry>> changes)
    {
        ArgumentNullException.ThrowIfNull(changes);
        var frames = new SortedDictionary<int, FrameEntry>((IDictionary<int, FrameEntry>)Frames.ToDictionary());
        foreach ((int frame, FrameEntry entry) in changes)
        {
            frames[frame] = entry;
        }

        return this with { Frames = frames };
    }

    /// <summary>Whether text may stand in a line of the file: no line breaks or other control characters.</summary>
    /// <param name="text">The text.</param>
    /// <returns>True when it may.</returns>
    public static bool IsLineText(string text) => text is not null && !text.Any(char.IsControl);

    /// <summary>The same file with one frame's entry replaced.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="entry">Its new entry.</param>
    /// <returns>The new file.</returns>
    public ControlFile With(int frame, FrameEntry entry)
    {
        var frames = new SortedDictionary<int, FrameEntry>((IDictionary<int, FrameEntry>)Frames.ToDictionary()) { [frame] = entry };
        return this with { Frames = frames };
    }

    /// <summary>The text as read: raw lines (each with its own '\r'), which are frame lines, and their entries then.</summary>
    private sealed record Layout(bool Bom, string[] Raw, Dictionary<int, int> FrameAt, Dictionary<int, FrameEntry> Entries, string CarriageReturn);

    private static bool IsKey(ReadOnlySpan<char> key)
    {
        if (key.Length == 0 || !char.IsAsciiLetter(key[0]))
        {
            return false;
        }

        // '-' and '_' too, so that a misspelt key such as disc-outer is reported as an unknown setting (with the key
        // meant), not as a bad frame line; a frame line starts with a digit and never reads as one.
        foreach (char c in key)
        {
            if (!char.IsAsciiLetterOrDigit(c) && c is not '-' and not '_')
            {
                return false;
            }
        }

        return true;
    }

    private static (int Frame, FrameEntry Entry) ParseFrame(string line, string path, int number)
    {
        string[] parts = line.Split((char[]?)null, StringSplitOptions.RemoveEmptyEntries);
        if (parts.Length >= 5 && parts[1] == "4")
        {
            return ParseFailed(line, path, number);
        }

        if (parts.Length >= 6 && parts[1] == "1")
        {
            // {frame} 1 {worker} {time} {n}x {reason}: the reason follows the count, as a failed line's follows the time.
            (int retried, FrameEntry entry) = ParseFailed(line, path, number);
            int space = entry.Reason!.IndexOf(' ', StringComparison.Ordinal);
            if (space > 1 && entry.Reason[space - 1] == 'x'
                && int.TryParse(entry.Reason.AsSpan(0, space - 1), NumberStyles.None, CultureInfo.InvariantCulture, out int failures) && failures > 0)
            {
                return (retried, entry with { Status = FrameStatus.Pending, Failures = failures, Reason = entry.Reason[(space + 1)..].TrimStart() });
            }

            throw ControlFileException.At(path, number, $"expected '{{frame}} 1 {{worker}} {{time}} {{failures}}x {{reason}}', not '{line}'");
        }

        if (parts.Length == 5 && parts[1] == "3")
        {
            return ParseFinished(parts, line, path, number);
        }

        if (parts.Length == 6 && parts[1] == "3" && IsVersion(parts[5]))
        {
            (int finished, FrameEntry done) = ParseFinished(parts[..5], line, path, number);
            return (finished, done with { Version = parts[5] });
        }

        if (parts.Length == 5 && parts[1] == "2" && parts[4].Length > 1 && parts[4][^1] == 'x'
            && int.TryParse(parts[4].AsSpan(0, parts[4].Length - 1), NumberStyles.None, CultureInfo.InvariantCulture, out int tries) && tries > 0)
        {
            (int claimed, FrameEntry processing) = ParseFrame(string.Join(' ', parts[..4]), path, number);
            return (claimed, processing with { Failures = tries });
        }

        if (parts.Length is not (2 or 4) || !int.TryParse(parts[0], NumberStyles.None, CultureInfo.InvariantCulture, out int frame)
            || !int.TryParse(parts[1], NumberStyles.None, CultureInfo.InvariantCulture, out int code) || code is < 1 or > 3)
        {
            throw ControlFileException.At(path, number, $"expected a frame line '{{frame}} {{1|2|3}}', '{{frame}} 2 {{worker}} {{lease expiry}}' or '{{frame}} 4 {{worker}} {{time}} {{reason}}', not '{line}'");
        }

        var status = (FrameStatus)code;
        if (parts.Length == 2)
        {
            return (frame, new FrameEntry(status));
        }

        if (status != FrameStatus.Processing
            || !DateTimeOffset.TryParse(parts[3], CultureInfo.InvariantCulture, DateTimeStyles.AssumeUniversal | DateTimeStyles.AdjustToUniversal, out DateTimeOffset expiry))
        {
            throw ControlFileException.At(path, number, $"expected '{{frame}} 2 {{worker}} {{lease expiry, UTC ISO 8601}}', not '{line}'");
        }

        return (frame, new FrameEntry(status, parts[2], expiry));
    }

    /// <summary><c>{frame} 3 {worker} {time} {seconds}s</c>.</summary>
    private static (int Frame, FrameEntry Entry) ParseFinished(string[] parts, string line, string path, int number)
    {
        if (!int.TryParse(parts[0], NumberStyles.None, CultureInfo.InvariantCulture, out int frame)
            || !DateTimeOffset.TryParse(parts[3], CultureInfo.InvariantCulture, DateTimeStyles.AssumeUniversal | DateTimeStyles.AdjustToUniversal, out DateTimeOffset at)
            || !parts[4].EndsWith('s')
            || !double.TryParse(parts[4][..^1], NumberStyles.AllowDecimalPoint, CultureInfo.InvariantCulture, out double seconds)
            || !(seconds <= TimeSpan.MaxValue.TotalSeconds / 2))
        {
            throw ControlFileException.At(path, number, $"expected '{{frame}} 3 {{worker}} {{time, UTC ISO 8601}} {{seconds}}s', not '{line}'");
        }

        return (frame, new FrameEntry(FrameStatus.Finished, parts[2], null, at, null, TimeSpan.FromMilliseconds(Math.Round(seconds * 1000))));
    }

    /// <summary><c>{frame} 4 {worker} {time} {reason}</c>: the reason is the rest of the line, spaces and all.</summary>
    private static (int Frame, FrameEntry Entry) ParseFailed(string line, string path, int number)
    {
        int at = 0;
        var fields = new string[4];
        for (int f = 0; f < 4; f++)
        {
            while (at < line.Length && char.IsWhiteSpace(line[at]))
            {
                at++;
            }

            int start = at;
            while (at < line.Length && !char.IsWhiteSpace(line[at]))
            {
                at++;
            }

            fields[f] = line[start..at];
        }

        string reason = line[at..].Trim();
        if (!int.TryParse(fields[0], NumberStyles.None, CultureInfo.InvariantCulture, out int frame) || reason.Length == 0
            || !DateTimeOffset.TryParse(fields[3], CultureInfo.InvariantCulture, DateTimeStyles.AssumeUniversal | DateTimeStyles.AdjustToUniversal, out DateTimeOffset failedAt))
        {
            throw ControlFileException.At(path, number, $"expected '{{frame}} 4 {{worker}} {{time, UTC ISO 8601}} {{reason}}', not '{line}'");
        }

        return (frame, new FrameEntry(FrameStatus.Failed, fields[2], null, failedAt, reason));
    }
}
