using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Reflection;
using GraviRayTrace.Scenes;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.Formats.Png;

namespace GraviRayTrace.Rendering;

/// <summary>
/// How a frame was made, carried in its PNG as text chunks: the program and its version (<c>Software</c>), the
/// frame and control file it belongs to, the tolerance the picture chose, and every scene and render setting as
/// <c>key=value</c> lines of the parameter table, enough for <c>still --from-png</c> to render it again.
/// </summary>
/// <remarks>
/// Nothing that differs between the machines of a farm is written (no time, host or absolute path): a frame's
/// bytes stay the same whoever renders it. Texture paths inside the control file's folder are written relative to
/// it, with '/' between folders.
/// </remarks>
public sealed class FrameRecord
{
    /// <summary>The keyword of the settings chunk.</summary>
    public const string SettingsKeyword = "graviray settings";

    /// <summary>The keyword of the frame number's chunk.</summary>
    public const string FrameKeyword = "graviray frame";

    /// <summary>The keyword of the control file's name.</summary>
    public const string ControlKeyword = "graviray control file";

    /// <summary>The keyword of the tolerance the picture was traced at.</summary>
    public const string ToleranceKeyword = "graviray tolerance";

    private FrameRecord(IReadOnlyList<KeyValuePair<string, string>> entries) => Entries = entries;

    /// <summary>Gets the chunks, keyword and text, in the order written.</summary>
    public IReadOnlyList<KeyValuePair<string, string>> Entries { get; }

    /// <summary>Gets the program and version that wrote the frames ("graviray 1.0.0+abc").</summary>
    public static string Software { get; } = "graviray " + (typeof(FrameRecord).Assembly.GetCustomAttribute<AssemblyInformationalVersionAttribute>()?.InformationalVersion ?? "unknown");

    /// <summary>The record of a frame about to be rendered.</summary>
    /// <param name="scene">Its scene.</param>
    /// <param name="settings">Its render settings.</param>
    /// <param name="frame">Its frame number in a film, if it is one.</param>
    /// <param name="controlFile">Its control file's full path, if it has one (only the name is written).</param>
    /// <returns>The record.</returns>
    public static FrameRecord Of(SceneDescription scene, RenderSettings settings, int? frame = null, string? controlFile = null)
    {
        ArgumentNullException.ThrowIfNull(scene);
        ArgumentNullException.ThrowIfNull(settings);
        string? folder = controlFile is null ? null : Path.GetDirectoryName(Path.GetFullPath(controlFile));
        var values = new ParameterValues
        {
            Scene = scene with { SkyTexture = Relative(scene.SkyTexture, folder), DiscTexture = Relative(scene.DiscTexture, folder) },
            Render = settings,
        };
        string lines = string.Join("\n", Parameters.All
            .Where(p => (p.Use & ParameterUse.Still) != 0 && p != Parameters.Threads)
            .Select(p => (p.Key, Text: p.Format(values), Parameter: p))
            // A value shown by a word that is not a setting ("ISCO", "shipped") is the default: left out, it is the
            // default again when read back.
            .Where(x => x.Parameter.TryApply(new ParameterValues(), x.Text) is null)
            .Where(x => !(x.Parameter == Parameters.SkyTexture && scene.SkyTexture is null) && !(x.Parameter == Parameters.DiscTexture && scene.DiscTexture is null))
            .Select(x => x.Key + "=" + x.Text));
        var entries = new List<KeyValuePair<string, string>> { new("Software", Software) };
        if (frame is int n)
        {
            entries.Add(new(FrameKeyword, n.ToString(CultureInfo.InvariantCulture)));
        }

        if (controlFile is not null)
        {
            entries.Add(new(ControlKeyword, Path.GetFileName(controlFile)));
        }

        entries.Add(new(ToleranceKeyword, PictureTolerance.Of(scene, settings.Width, settings.Height).ToString("R", CultureInfo.InvariantCulture)));
        entries.Add(new(SettingsKeyword, lines));
        return new FrameRecord(entries);
    }

    /// <summary>Reads the record of a PNG (its header chunks only; the pixels are not decoded).</summary>
    /// <param name="png">The PNG file.</param>
    /// <returns>The record, or null when the PNG has none.</returns>
    /// <exception cref="UnknownImageFormatException">It is not an image.</exception>
    public static FrameRecord? Read(string png)
    {
        IImageInfo? info = Image.Identify(png) ?? throw new UnknownImageFormatException($"{png} is not a PNG");
        PngMetadata metadata = info.Metadata.GetPngMetadata();
        var entries = metadata.TextData.Select(t => new KeyValuePair<string, string>(t.Keyword, t.Value)).ToList();
        return entries.Any(e => e.Key == SettingsKeyword) ? new FrameRecord(entries) : null;
    }

    /// <summary>A chunk's text, or null.</summary>
    /// <param name="keyword">The keyword.</param>
    /// <returns>The text.</returns>
    public string? this[string keyword] => Entries.FirstOrDefault(e => e.Key == keyword).Value;

    /// <summary>The settings as the parameter table reads them, validated as a whole.</summary>
    /// <param name="textureBase">The folder relative texture paths start from.</param>
    /// <returns>The values, or the first problem ("spin: must be ...").</returns>
    public (ParameterValues? Values, string? Problem) ToValues(string textureBase)
    {
        ArgumentNullException.ThrowIfNull(textureBase);
        var values = new ParameterValues();
        foreach (string line in (this[SettingsKeyword] ?? string.Empty).Split('\n', StringSplitOptions.RemoveEmptyEntries))
        {
            int equals = line.IndexOf('=', StringComparison.Ordinal);
            Parameter? parameter = equals > 0 ? Parameters.ByKey(line[..equals]) : null;
            if (parameter is null)
            {
                return (null, $"'{line}' is not a setting this version knows");
            }

            if (parameter.TryApply(values, line[(equals + 1)..]) is string error)
            {
                return (null, $"{parameter.Key}: {error}");
            }
        }

        values.Scene = values.Scene with
        {
            SkyTexture = values.Scene.SkyTexture is string sky ? Path.GetFullPath(Path.Combine(textureBase, sky)) : null,
            DiscTexture = values.Scene.DiscTexture is string disc ? Path.GetFullPath(Path.Combine(textureBase, disc)) : null,
        };
        return Parameters.Validate(values) is { } problem ? (null, $"{problem.Parameter.Key}: {problem.Message}") : (values, null);
    }

    /// <summary>Adds the record to an image's PNG metadata.</summary>
    /// <param name="image">The image about to be saved.</param>
    public void WriteTo(Image image)
    {
        ArgumentNullException.ThrowIfNull(image);
        PngMetadata png = image.Metadata.GetPngMetadata();
        foreach ((string keyword, string text) in Entries)
        {
            png.TextData.Add(new PngTextData(keyword, text, string.Empty, string.Empty));
        }
    }

    private static string? Relative(string? path, string? folder)
    {
        if (path is null || folder is null)
        {
            return path;
        }

        string relative = Path.GetRelativePath(folder, path);
        return relative.StartsWith("..", StringComparison.Ordinal) || Path.IsPathRooted(relative) ? path : relative.Replace('\\', '/');
    }
}
