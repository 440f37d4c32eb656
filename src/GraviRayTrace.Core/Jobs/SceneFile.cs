using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Text;
using System.Text.Json;
using GraviRayTrace.IO;
using GraviRayTrace.Numerics;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Jobs;

/// <summary>
/// A scene file: a camera path given by keyframes in JSON, read through System.Text.Json's reader so every error
/// names the file, the line and the JSON path. A control file names it on line 1: <c>Keyframes scenes/orbit.json</c>.
/// </summary>
/// <remarks>
/// <code>
/// {
///   "description": "a slow orbit",          // optional
///   "angles": "shortest",                   // or "as-given"
///   "keyframes": [
///     { "time": 0,  "distance": 40, "inclination": 80, "viewAngle": 0, "fov": 60 },
///     { "time": 20, "viewAngle": 90, "spin": 0.99 }
///   ]
/// }
/// </code>
/// Each keyframe has <c>time</c> (seconds) or <c>frame</c> (one of them for the whole file, strictly increasing)
/// and any of the scene keys of the parameter table that a frame may change (<see cref="Keys"/>). Numbers are
/// interpolated against time by monotone cubic Hermite curves (<see cref="MonotoneCubic"/>), each key through the
/// keyframes that give it and held before the first and after the last; switches, lists and names take effect at the
/// keyframe that gives them and hold until the next (before the first, the control file's value stands). A key no
/// keyframe gives comes from the control file's settings.
/// With <c>"angles": "shortest"</c> (the default) each keyframe's viewAngle and cameraTilt is moved by whole turns to
/// within 180 degrees of the one before, so 350 then 10 turns 20 degrees, not 340; "as-given" takes them literally,
/// so 0, 360, 720 is two turns.
/// </remarks>
public sealed class SceneFile
{
    /// <summary>The most a scene file may hold (1 MiB): thousands of keyframes.</summary>
    public const int MaxBytes = 1 << 20;

    // The parameter table's scene-file keys (ParameterUse.SceneFile), in its order.
    private static readonly Parameter[] s_keys = [.. Parameters.All.Where(p => (p.Use & ParameterUse.SceneFile) != 0)];

    private readonly List<Channel> _channels;

    private SceneFile(string path, string? description, bool byFrame, double last, List<Channel> channels)
    {
        Path = path;
        Description = description;
        ByFrame = byFrame;
        Last = last;
        _channels = channels;
    }

    /// <summary>Gets the keys a keyframe may give.</summary>
    public static IReadOnlyList<Parameter> Keys => s_keys;

    /// <summary>Gets the file's full path.</summary>
    public string Path { get; }

    /// <summary>Gets the file's description, if it has one.</summary>
    public string? Description { get; }

    /// <summary>Gets a value indicating whether the keyframes give frames (else seconds).</summary>
    public bool ByFrame { get; }

    /// <summary>Gets the last keyframe's frame or time.</summary>
    public double Last { get; }

    /// <summary>Gets the keys the keyframes give.</summary>
    public IReadOnlyCollection<string> GivenKeys => _channels.Select(c => c.Parameter.Key).ToArray();

    /// <summary>Reads a scene file (bounded, regular files only).</summary>
    /// <param name="path">The file.</param>
    /// <returns>The scene file.</returns>
    /// <exception cref="ControlFileException">It cannot be read or is wrong: the message names the file, the line and the JSON path.</exception>
    public static SceneFile Load(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        string full = System.IO.Path.GetFullPath(path);
        byte[] bytes;
        try
        {
            bytes = FileKinds.ReadBounded(full, MaxBytes);
        }
        catch (FileProblemException e)
        {
            throw new ControlFileException($"{full}: {e.Problem}", e);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            throw new ControlFileException($"{full}: cannot be read: {e.Message}", e);
        }

        try
        {
            bytes = TextFiles.ToUtf8(bytes, full, "scene file");
        }
        catch (FileProblemException e)
        {
            throw new ControlFileException(e.Message, e);
        }

        return Parse(bytes, full);
    }

    /// <summary>Parses a scene file's bytes.</summary>
    /// <param name="utf8">The JSON.</param>
    /// <param name="path">Its path, for messages.</param>
    /// <returns>The scene file.</returns>
    /// <exception cref="ControlFileException">It is wrong: the message names the file, the line and the JSON path.</exception>
    public static SceneFile Parse(ReadOnlySpan<byte> utf8, string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        Node root;
        try
        {
            var reader = new Utf8JsonReader(utf8, new JsonReaderOptions { CommentHandling = JsonCommentHandling.Skip, AllowTrailingCommas = true, MaxDepth = 16 });
            if (!reader.Read())
            {
                throw new ControlFileException($"{path}:1: empty file (expected a JSON object with \"keyframes\")");
            }

            root = Node.Read(ref reader);
            if (reader.Read())
            {
                throw new ControlFileException($"{path}:{LineOf(utf8, reader.TokenStartIndex)}: more after the JSON object");
            }
        }
        catch (JsonException e)
        {
            // The reader counts lines from 0.
            throw new ControlFileException(string.Create(CultureInfo.InvariantCulture, $"{path}:{(e.LineNumber ?? 0) + 1}: not valid JSON: {FirstSentence(e.Message)}"), e);
        }
        catch (InvalidOperationException e)
        {
            // A string the reader cannot give as text: a lone surrogate escape such as "\ud800", or bytes that are not
            // UTF-8 inside a string.
            throw new ControlFileException($"{path}: a string holds an escape or bytes that are no text (a lone \\uD800-\\uDFFF surrogate?): {FirstSentence(e.Message)}", e);
        }

        return new Builder(utf8, path).Build(root);
    }

    /// <summary>The scene of a frame: the control file's scene with the keyframes' values at the frame's time.</summary>
    /// <param name="values">The control file's values (changed in place).</param>
    /// <param name="frame">The frame.</param>
    /// <param name="fps">Frames per second.</param>
    public void Apply(ParameterValues values, int frame, double fps)
    {
        ArgumentNullException.ThrowIfNull(values);
        double x = ByFrame ? frame : frame / fps;
        foreach (Channel channel in _channels)
        {
            channel.Apply(values, x);
        }
    }

    /// <summary>The frame count at a frame rate: up to and including the last keyframe.</summary>
    /// <param name="fps">Frames per second.</param>
    /// <returns>The count.</returns>
    public int FrameCount(double fps) => (int)Math.Min(int.MaxValue, Math.Floor((ByFrame ? Last : Last * fps) + 1e-9) + 1);

    private static int LineOf(ReadOnlySpan<byte> utf8, long offset)
    {
        int end = (int)Math.Min(offset, utf8.Length);
        return utf8[..end].Count((byte)'\n') + 1;
    }

    private static string FirstSentence(string message)
    {
        int cut = message.IndexOf(" Path:", StringComparison.Ordinal);
        return (cut > 0 ? message[..cut] : message).Trim();
    }

    /// <summary>One key's values along the path.</summary>
    private abstract class Channel(Parameter parameter)
    {
        public Parameter Parameter { get; } = parameter;

        public abstract void Apply(ParameterValues values, double x);
    }

    private sealed class NumberChannel(Parameter parameter, MonotoneCubic curve, Action<ParameterValues, double> set) : Channel(parameter)
    {
        public override void Apply(ParameterValues values, double x) => set(values, curve.Evaluate(x));
    }

    /// <summary>A value held from the keyframe that gives it until the next that does.</summary>
    private sealed class StepChannel(Parameter parameter, double[] x, string[] text) : Channel(parameter)
    {
        public override void Apply(ParameterValues values, double at)
        {
            int i = Array.BinarySearch(x, at);
            i = i >= 0 ? i : ~i - 1;
            if (i >= 0)
            {
                Parameter.TryApply(values, text[i]);
            }
        }
    }

    /// <summary>A JSON value with the byte offset where it starts, so errors can name its line.</summary>
    private sealed class Node
    {
        public JsonTokenType Kind { get; private init; }

        public long Offset { get; private init; }

        public string? Text { get; private init; }

        public double Number { get; private init; }

        public List<(string Name, long Offset, Node Value)> Members { get; } = [];

        public List<Node> Items { get; } = [];

        public static Node Read(ref Utf8JsonReader reader)
        {
            long offset = reader.TokenStartIndex;
            switch (reader.TokenType)
            {
                case JsonTokenType.StartObject:
                {
                    var node = new Node { Kind = JsonTokenType.StartObject, Offset = offset };
                    while (reader.Read() && reader.TokenType != JsonTokenType.EndObject)
                    {
                        string name = reader.GetString()!;
                        long at = reader.TokenStartIndex;
                        reader.Read();
                        node.Members.Add((name, at, Read(ref reader)));
                    }

                    return node;
                }

                case JsonTokenType.StartArray:
                {
                    var node = new Node { Kind = JsonTokenType.StartArray, Offset = offset };
                    while (reader.Read() && reader.TokenType != JsonTokenType.EndArray)
                    {
                        node.Items.Add(Read(ref reader));
                    }

                    return node;
                }

                case JsonTokenType.String:
                    return new Node { Kind = JsonTokenType.String, Offset = offset, Text = reader.GetString() };

                case JsonTokenType.Number:
                    // A number too large for a double reads as infinity and is refused by the key's check.
                    return new Node
                    {
                        Kind = JsonTokenType.Number,
                        Offset = offset,
                        Number = reader.TryGetDouble(out double x) ? x : double.PositiveInfinity,
                        Text = Encoding.UTF8.GetString(reader.HasValueSequence ? System.Buffers.BuffersExtensions.ToArray(reader.ValueSequence) : reader.ValueSpan),
                    };

                default:
                    return new Node { Kind = reader.TokenType, Offset = offset, Text = reader.TokenType switch { JsonTokenType.True => "true", JsonTokenType.False => "false", _ => "null" } };
            }
        }

        public string Describe() => Kind switch
        {
            JsonTokenType.StartObject => "an object",
            JsonTokenType.StartArray => "an array",
            JsonTokenType.String => "a string",
            JsonTokenType.Number => "a number",
            JsonTokenType.Null => "null",
            _ => "true or false",
        };
    }

    private sealed class Builder
    {
        private readonly byte[] _utf8;
        private readonly string _path;

        public Builder(ReadOnlySpan<byte> utf8, string path)
        {
            _utf8 = utf8.ToArray();
            _path = path;
        }

        public SceneFile Build(Node root)
        {
            if (root.Kind != JsonTokenType.StartObject)
            {
                throw Error(root, "$", $"expected an object with \"keyframes\", not {root.Describe()}");
            }

            string? description = null;
            bool shortest = true;
            Node? keyframes = null;
            var seen = new HashSet<string>(StringComparer.Ordinal);
            foreach ((string name, long at, Node value) in root.Members)
            {
                string jsonPath = "$." + name;
                if (!seen.Add(name))
                {
                    throw Error(at, jsonPath, "given twice");
                }

                switch (name)
                {
                    case "description":
                        description = value.Kind == JsonTokenType.String ? value.Text : throw Error(value, jsonPath, $"expected a string, not {value.Describe()}");
                        break;
                    case "angles":
                        shortest = value.Kind == JsonTokenType.String && value.Text is "shortest" or "as-given"
                            ? value.Text == "shortest"
                            : throw Error(value, jsonPath, "expected \"shortest\" or \"as-given\"");
                        break;
                    case "keyframes":
                        keyframes = value;
                        break;
                    case "$schema":
                        // For editors (graviray scene schema writes the file); the program reads nothing from it.
                        break;
                    default:
                        throw Error(at, jsonPath, $"unknown key '{name}' ({Near(name, ["description", "angles", "keyframes", "$schema"])}known: description, angles, keyframes, $schema)");
                }
            }

            if (keyframes is null)
            {
                throw Error(root, "$", "has no \"keyframes\"");
            }

            if (keyframes.Kind != JsonTokenType.StartArray || keyframes.Items.Count == 0)
            {
                throw Error(keyframes, "$.keyframes", "expected an array of at least one keyframe object");
            }

            return Keyframes(keyframes, description, shortest);
        }

        private SceneFile Keyframes(Node keyframes, string? description, bool shortest)
        {
            bool? byFrame = null;
            var times = new List<double>();
            var given = new Dictionary<Parameter, List<(int Index, Node Value)>>();
            for (int k = 0; k < keyframes.Items.Count; k++)
            {
                Node keyframe = keyframes.Items[k];
                string at = string.Create(CultureInfo.InvariantCulture, $"$.keyframes[{k}]");
                if (keyframe.Kind != JsonTokenType.StartObject)
                {
                    throw Error(keyframe, at, $"expected a keyframe object, not {keyframe.Describe()}");
                }

                double? time = null;
                var seen = new HashSet<string>(StringComparer.Ordinal);
                foreach ((string name, long offset, Node value) in keyframe.Members)
                {
                    string jsonPath = at + "." + name;
                    if (!seen.Add(name))
                    {
                        throw Error(offset, jsonPath, "given twice");
                    }

                    if (name is "time" or "frame")
                    {
                        if (time is not null)
                        {
                            throw Error(offset, jsonPath, "a keyframe gives time or frame, not both");
                        }

                        bool isFrame = name == "frame";
                        if (byFrame is bool b && b != isFrame)
                        {
                            throw Error(offset, jsonPath, $"every keyframe of a file gives the same one of time and frame (keyframe 0 gives {(b ? "frame" : "time")})");
                        }

                        byFrame = isFrame;
                        if (value.Kind != JsonTokenType.Number || !double.IsFinite(value.Number) || value.Number < 0 || value.Number > 1e7
                            || (isFrame && value.Number != Math.Floor(value.Number)))
                        {
                            throw Error(value, jsonPath, isFrame ? "expected a whole frame number from 0 to 1e7" : "expected a time in seconds from 0 to 1e7");
                        }

                        if (times.Count > 0 && !(value.Number > times[^1]))
                        {
                            throw Error(value, jsonPath, string.Create(CultureInfo.InvariantCulture, $"keyframes must go forward: {value.Number:R} is not after {times[^1]:R}"));
                        }

                        time = value.Number;
                        continue;
                    }

                    Parameter parameter = s_keys.FirstOrDefault(p => p.Key == name)
                        ?? throw Error(offset, jsonPath, $"unknown key '{name}' ({Near(name, s_keys.Select(p => p.Key).Prepend("frame").Prepend("time"))}known: time, frame, {string.Join(", ", s_keys.Select(p => p.Key))})");
                    string? text = value.Kind switch
                    {
                        JsonTokenType.Number or JsonTokenType.String or JsonTokenType.True or JsonTokenType.False => value.Text,
                        _ => null,
                    };
                    if (text is null || (IsNumber(parameter) && value.Kind != JsonTokenType.Number))
                    {
                        throw Error(value, jsonPath, $"expected {(IsNumber(parameter) ? "a number" : parameter.IsSwitch ? "true or false" : "a string or number")}, not {value.Describe()}");
                    }

                    // Each value is checked alone here (its form and its own range); the whole scene of every frame
                    // is checked again when the control file is compiled.
                    var probe = new ParameterValues();
                    if (parameter.TryApply(probe, text) is string form)
                    {
                        throw Error(value, jsonPath, form);
                    }

                    if (parameter.Check(probe) is string range)
                    {
                        throw Error(value, jsonPath, $"{parameter.Key} {range}");
                    }

                    if (parameter == Parameters.FieldOfView && value.Number == 0)
                    {
                        throw Error(value, jsonPath, "a keyframe's fov must be above 0; give cameraAperture (and no fov) for the 2015 framing");
                    }

                    if (!given.TryGetValue(parameter, out List<(int, Node)>? list))
                    {
                        given[parameter] = list = [];
                    }

                    list.Add((k, value));
                }

                times.Add(time ?? throw Error(keyframe, at, "has no time (seconds) or frame"));
            }

            if (given.ContainsKey(Parameters.CameraAperture) && given.TryGetValue(Parameters.FieldOfView, out var fov))
            {
                throw Error(fov[0].Value, string.Create(CultureInfo.InvariantCulture, $"$.keyframes[{fov[0].Index}].fov"), "give fov or cameraAperture in a scene file, not both");
            }

            var channels = new List<Channel>();
            foreach (Parameter parameter in s_keys)
            {
                if (!given.TryGetValue(parameter, out List<(int Index, Node Value)>? list))
                {
                    continue;
                }

                double[] x = list.Select(v => times[v.Index]).ToArray();
                channels.Add(parameter switch
                {
                    Parameter<double> number => Numbers(number, x, list.Select(v => v.Value.Number).ToArray(), shortest && (parameter == Parameters.ViewAngle || parameter == Parameters.CameraTilt), (values, y) => number.Set(values, y)),
                    Parameter<double?> optional => Numbers(optional, x, list.Select(v => v.Value.Number).ToArray(), false, (values, y) => optional.Set(values, y)),
                    _ => new StepChannel(parameter, x, list.Select(v => v.Value.Text!).ToArray()),
                });
            }

            if (given.ContainsKey(Parameters.CameraAperture))
            {
                // The aperture frames the picture only without an explicit field of view.
                channels.Add(new StepChannel(Parameters.FieldOfView, [double.NegativeInfinity], ["0"]));
            }

            return new SceneFile(_path, description, byFrame ?? false, times[^1], channels);
        }

        private static bool IsNumber(Parameter parameter) => parameter is Parameter<double> or Parameter<double?>;

        private static NumberChannel Numbers(Parameter parameter, double[] x, double[] y, bool unwrap, Action<ParameterValues, double> set)
        {
            if (unwrap)
            {
                for (int i = 1; i < y.Length; i++)
                {
                    double turns = Math.Round((y[i] - y[i - 1]) / 360);
                    y[i] -= 360 * turns;
                }
            }

            return new NumberChannel(parameter, new MonotoneCubic(x, y), set);
        }

        private ControlFileException Error(Node node, string jsonPath, string message) => Error(node.Offset, jsonPath, message);

        private ControlFileException Error(long offset, string jsonPath, string message) =>
            ControlFileException.At(_path, LineOf(_utf8, offset), $"{jsonPath}: {message}");
    }

    /// <summary>"did you mean 'distance'? " where a known key is near the one given, else nothing.</summary>
    private static string Near(string name, IEnumerable<string> known) =>
        Parameters.DidYouMean(name, known) is string near ? $"did you mean '{near}'? " : string.Empty;
}

/// <summary>The camera path of a scene file, as a control file's line 1 <c>Keyframes FILE</c> names it.</summary>
/// <param name="file">The scene file.</param>
public sealed class KeyframeSceneGenerator(SceneFile file) : ISceneGenerator
{
    /// <summary>Gets the scene file.</summary>
    public SceneFile File { get; } = file;

    /// <inheritdoc />
    public string Name => "Keyframes " + System.IO.Path.GetFileName(File.Path);

    /// <inheritdoc />
    public IReadOnlyList<string> Aliases => [];

    /// <inheritdoc />
    public IReadOnlyCollection<string> PathKeys => File.GivenKeys;

    /// <inheritdoc />
    public int FrameCount(double fps) => File.FrameCount(fps);

    /// <inheritdoc />
    public SceneDescription Frame(SceneDescription baseScene, int frame, double fps)
    {
        ArgumentNullException.ThrowIfNull(baseScene);
        var values = new ParameterValues { Scene = baseScene };
        File.Apply(values, frame, fps);
        return values.Scene;
    }
}
