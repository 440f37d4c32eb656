using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using System.Text;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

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
}

/// <summary>One frame line: <c>{frame} {status}</c>, or <c>{frame} 2 {worker} {lease expiry}</c> while claimed.</summary>
/// <param name="Status">The state.</param>
/// <param name="Holder">The worker holding it (processing only; null in a 2015 file).</param>
/// <param name="LeaseExpiry">When the claim lapses (processing only; null in a 2015 file: such a claim never lapses by itself).</param>
public readonly record struct FrameEntry(FrameStatus Status, string? Holder = null, DateTimeOffset? LeaseExpiry = null)
{
    /// <summary>Gets a pending frame.</summary>
    public static FrameEntry Pending => new(FrameStatus.Pending);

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

    /// <summary>Creates the exception for a line.</summary>
    /// <param name="path">The file.</param>
    /// <param name="line">1-based line number.</param>
    /// <param name="message">What was expected.</param>
    /// <returns>The exception.</returns>
    public static ControlFileException At(string path, int line, string message) => new($"{path}:{line}: {message}");
}

/// <summary>
/// The control file shared by every worker. The 2015 format, readable as it is: line 1 the scene generator,
/// line 2 the output folder (relative to the control file's folder), line 3 <c>width height</c>, line 4 frames per
/// second, line 5 the quality, then frame lines <c>{frame} {status}</c> (1 pending, 2 processing, 3 finished).
/// Extensions every worker honours: scene settings as <c>key=value</c> lines after line 5, and a processing line
/// <c>{frame} 2 {worker} {lease expiry, UTC ISO 8601}</c>. A UTF-8 byte-order mark is optional, line ends LF or CRLF,
/// blank lines and lines starting with # are ignored.
/// </summary>
public sealed record ControlFile
{
    /// <summary>The scene settings a control file may carry, with what they set.</summary>
    public static readonly IReadOnlyList<string> SettingKeys =
        ["spin", "effects", "skyTexture", "discTexture", "tolerance", "discInner", "discOuter", "counterRotating", "discTemperature", "threshold"];

    /// <summary>Gets the scene generator's name (2015 assembly-qualified names, type names and short names).</summary>
    public required string Generator { get; init; }

    /// <summary>Gets the output folder as written (relative paths are relative to the control file's folder).</summary>
    public required string OutputFolder { get; init; }

    /// <summary>Gets the frame width.</summary>
    public required int Width { get; init; }

    /// <summary>Gets the frame height.</summary>
    public required int Height { get; init; }

    /// <summary>Gets the frames per second of the camera path.</summary>
    public required double Fps { get; init; }

    /// <summary>Gets the quality mode.</summary>
    public required QualityMode Quality { get; init; }

    /// <summary>Gets the key=value settings, in file order.</summary>
    public IReadOnlyList<KeyValuePair<string, string>> Settings { get; init; } = [];

    /// <summary>Gets the line of each setting in the parsed file (for messages).</summary>
    internal IReadOnlyDictionary<string, int> SettingLines { get; init; } = new Dictionary<string, int>();

    /// <summary>Gets the frames by number.</summary>
    public IReadOnlyDictionary<int, FrameEntry> Frames { get; init; } = new SortedDictionary<int, FrameEntry>();

    /// <summary>Parses a control file's text.</summary>
    /// <param name="text">The content.</param>
    /// <param name="path">The file, for messages.</param>
    /// <returns>The control file.</returns>
    /// <exception cref="ControlFileException">A line is not what was expected.</exception>
    public static ControlFile Parse(string text, string path)
    {
        ArgumentNullException.ThrowIfNull(text);
        if (text.Length > 0 && text[0] == '\uFEFF')
        {
            text = text[1..];
        }

        string[] lines = text.Replace("\r\n", "\n", StringComparison.Ordinal).Split('\n');
        var header = new List<(int Number, string Text)>();
        int i = 0;
        for (; i < lines.Length && header.Count < 5; i++)
        {
            string line = lines[i].Trim();
            if (line.Length > 0 && line[0] != '#')
            {
                header.Add((i + 1, line));
            }
        }

        if (header.Count < 5)
        {
            throw ControlFileException.At(path, i, "expected 5 header lines: generator, output folder, 'width height', frames per second, quality");
        }

        string generator = header[0].Text;
        string output = header[1].Text;
        string[] size = header[2].Text.Split((char[]?)null, StringSplitOptions.RemoveEmptyEntries);
        if (size.Length != 2 || !int.TryParse(size[0], NumberStyles.None, CultureInfo.InvariantCulture, out int width)
            || !int.TryParse(size[1], NumberStyles.None, CultureInfo.InvariantCulture, out int height) || width < 1 || height < 1)
        {
            throw ControlFileException.At(path, header[2].Number, $"expected 'width height' as two whole numbers >= 1, not '{header[2].Text}'");
        }

        if (!double.TryParse(header[3].Text, NumberStyles.Float, CultureInfo.InvariantCulture, out double fps) || !(fps > 0) || !double.IsFinite(fps))
        {
            throw ControlFileException.At(path, header[3].Number, $"expected frames per second (a number > 0), not '{header[3].Text}'");
        }

        if (!Enum.TryParse(header[4].Text, ignoreCase: true, out QualityMode quality) || !Enum.IsDefined(quality) || char.IsDigit(header[4].Text[0]))
        {
            throw ControlFileException.At(path, header[4].Number, $"expected a quality (Low, Medium, High, UltraHigh), not '{header[4].Text}'");
        }

        var settings = new List<KeyValuePair<string, string>>();
        var settingLines = new Dictionary<string, int>();
        var frames = new SortedDictionary<int, FrameEntry>();
        for (; i < lines.Length; i++)
        {
            string line = lines[i].Trim();
            int number = i + 1;
            if (line.Length == 0 || line[0] == '#')
            {
                continue;
            }

            int equals = line.IndexOf('=', StringComparison.Ordinal);
            if (equals >= 0)
            {
                string key = line[..equals].Trim(), value = line[(equals + 1)..].Trim();
                if (!SettingKeys.Contains(key, StringComparer.Ordinal))
                {
                    throw ControlFileException.At(path, number, $"unknown setting '{key}' (known: {string.Join(", ", SettingKeys)})");
                }

                if (frames.Count > 0)
                {
                    throw ControlFileException.At(path, number, "settings must come before the frame lines");
                }

                settings.Add(new(key, value));
                settingLines[key] = number;
                continue;
            }

            (int frame, FrameEntry entry) = ParseFrame(line, path, number);
            if (!frames.TryAdd(frame, entry))
            {
                throw ControlFileException.At(path, number, $"frame {frame} is listed twice");
            }
        }

        var file = new ControlFile { Generator = generator, OutputFolder = output, Width = width, Height = height, Fps = fps, Quality = quality, Settings = settings, SettingLines = settingLines, Frames = frames };
        file.BaseScene(path); // validates the settings now, with their line in the message
        return file;
    }

    /// <summary>The file's text: the same format, LF line ends, no byte-order mark.</summary>
    /// <returns>The text.</returns>
    public string Format()
    {
        var text = new StringBuilder();
        text.Append(Generator).Append('\n').Append(OutputFolder).Append('\n');
        text.Append(CultureInfo.InvariantCulture, $"{Width} {Height}\n{Fps.ToString("R", CultureInfo.InvariantCulture)}\n{Quality}\n");
        foreach (KeyValuePair<string, string> setting in Settings)
        {
            text.Append(setting.Key).Append('=').Append(setting.Value).Append('\n');
        }

        foreach ((int frame, FrameEntry entry) in Frames)
        {
            text.Append(frame.ToString(CultureInfo.InvariantCulture)).Append(' ').Append((int)entry.Status);
            if (entry.Status == FrameStatus.Processing && entry.Holder is not null)
            {
                text.Append(' ').Append(entry.Holder);
                if (entry.LeaseExpiry is DateTimeOffset expiry)
                {
                    text.Append(' ').Append(expiry.UtcDateTime.ToString("yyyy-MM-dd'T'HH:mm:ss.fff'Z'", CultureInfo.InvariantCulture));
                }
            }

            text.Append('\n');
        }

        return text.ToString();
    }

    /// <summary>The same file with one frame's entry replaced.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="entry">Its new entry.</param>
    /// <returns>The new file.</returns>
    public ControlFile With(int frame, FrameEntry entry)
    {
        var frames = new SortedDictionary<int, FrameEntry>((IDictionary<int, FrameEntry>)Frames.ToDictionary()) { [frame] = entry };
        return this with { Frames = frames };
    }

    /// <summary>The scene every frame shares (the settings on top of the defaults), checked.</summary>
    /// <param name="path">The control file, for messages.</param>
    /// <returns>The base scene.</returns>
    public SceneDescription BaseScene(string path)
    {
        var scene = new SceneDescription();
        foreach ((string key, string value) in Settings)
        {
            scene = Apply(scene, key, value, path);
        }

        return scene;
    }

    /// <summary>The quality-mode threshold (setting <c>threshold</c>, else the default).</summary>
    public double Threshold => Settings.LastOrDefault(s => s.Key == "threshold").Value is string t
        && double.TryParse(t, NumberStyles.Float, CultureInfo.InvariantCulture, out double value) ? value : RenderSettings.DefaultThreshold;

    /// <summary>The generator this file names, from the registry.</summary>
    /// <param name="path">The control file, for messages.</param>
    /// <returns>The generator.</returns>
    public ISceneGenerator FindGenerator(string path) => SceneGenerators.Find(Generator)
        ?? throw ControlFileException.At(path, 1, $"unknown scene generator '{Generator}' (known: {string.Join(", ", SceneGenerators.All.Select(g => g.Name))})");

    private static (int Frame, FrameEntry Entry) ParseFrame(string line, string path, int number)
    {
        string[] parts = line.Split((char[]?)null, StringSplitOptions.RemoveEmptyEntries);
        if (parts.Length is not (2 or 4) || !int.TryParse(parts[0], NumberStyles.None, CultureInfo.InvariantCulture, out int frame)
            || !int.TryParse(parts[1], NumberStyles.None, CultureInfo.InvariantCulture, out int code) || code is < 1 or > 3)
        {
            throw ControlFileException.At(path, number, $"expected a frame line '{{frame}} {{1|2|3}}' or '{{frame}} 2 {{worker}} {{lease expiry}}', not '{line}'");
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

    private SceneDescription Apply(SceneDescription scene, string key, string value, string path)
    {
        int line = LineOf(key);
        double Number()
        {
            return double.TryParse(value, NumberStyles.Float, CultureInfo.InvariantCulture, out double v) && double.IsFinite(v)
                ? v
                : throw ControlFileException.At(path, line, $"{key}: expected a number, not '{value}'");
        }

        SceneDescription result = key switch
        {
            "spin" => scene with { Spin = Number() },
            "tolerance" => scene with { Tolerance = Number() },
            "discInner" => scene with { DiscInner = Number() },
            "discOuter" => scene with { DiscOuter = Number() },
            "discTemperature" => scene with { DiscTemperature = Number() },
            "threshold" => Number() is >= 0 and <= 1 ? scene : throw ControlFileException.At(path, line, "threshold: expected a number in [0, 1]"),
            "counterRotating" => bool.TryParse(value, out bool b) ? scene with { CounterRotatingDisc = b } : throw ControlFileException.At(path, line, $"{key}: expected true or false, not '{value}'"),
            "skyTexture" => scene with { SkyTexture = value },
            "discTexture" => scene with { DiscTexture = value },
            _ => EffectNames.TryParse(value, out Effects effects, out string? error) ? scene with { Effects = effects } : throw ControlFileException.At(path, line, "effects: " + error),
        };
        if (result.Validate() is { } problem && key != "effects")
        {
            throw ControlFileException.At(path, line, $"{key}: {problem.Message}");
        }

        return result;
    }

    private int LineOf(string key) => SettingLines.TryGetValue(key, out int line) ? line : 5;
}
