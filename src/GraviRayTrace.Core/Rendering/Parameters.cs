using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using System.Text;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>Where a parameter may be given.</summary>
[Flags]
public enum ParameterUse
{
    /// <summary>Nowhere but in code.</summary>
    None = 0,

    /// <summary>As a flag of <c>graviray still</c>.</summary>
    Still = 1,

    /// <summary>As a <c>key=value</c> line of a control file (and <c>control init --set key=value</c>).</summary>
    ControlFile = 2,

    /// <summary>Set for each frame by a camera path: a control file's generator decides it, not a setting.</summary>
    Path = 4,

    /// <summary>As a key of a scene file's keyframes (<c>Keyframes FILE.json</c>): what a frame may change.</summary>
    SceneFile = 8,
}

/// <summary>The scene and render settings that parameters are read into; starts at the defaults.</summary>
public sealed class ParameterValues
{
    /// <summary>Gets or sets the scene.</summary>
    public SceneDescription Scene { get; set; } = new();

    /// <summary>Gets or sets the render settings.</summary>
    public RenderSettings Render { get; set; } = new(RenderSettings.DefaultWidth, RenderSettings.DefaultHeight, RenderSettings.DefaultQuality);

    /// <summary>Gets or sets how a control file's frames are named in its output folder.</summary>
    public FrameNaming FrameNames { get; set; }
}

/// <summary>How the 2015 aperture frames a picture.</summary>
public enum ApertureFraming
{
    /// <summary>0.02 r / A radians at the image edge.</summary>
    Angle = 0,

    /// <summary>tan(half-angle) = 0.02 r / A, as the 2015 program's image plane had it.</summary>
    Tangent2015 = 1,
}

/// <summary>How a control file's frame PNGs are named.</summary>
public enum FrameNaming
{
    /// <summary><c>frame00057.png</c>.</summary>
    Frame = 0,

    /// <summary><c>render_00057.png</c>, as the 2015 program named them.</summary>
    Render = 1,
}

/// <summary>A parameter that failed its check: which one, and why (without the place it was given).</summary>
/// <param name="Parameter">The parameter.</param>
/// <param name="Message">What is wrong.</param>
/// <param name="Related">The other parameters of a rule that joins several (to point at one the user gave).</param>
public sealed record ParameterProblem(Parameter Parameter, string Message, params Parameter[] Related);

/// <summary>
/// One scene or render parameter: its name, control-file key, CLI flag and aliases, unit, default, range check and
/// help, in one place. The <c>still</c> options, <c>control init --set</c>, the control-file reader, their error
/// messages and the README's option table are all made from <see cref="Parameters.All"/>.
/// </summary>
public abstract class Parameter
{
    private protected Parameter(string key, string flag, string unit, string range, string help, ParameterUse use, string[] aliases)
    {
        Key = key;
        Flag = flag;
        Unit = unit;
        Range = range;
        Help = help;
        Use = use;
        Aliases = aliases;
    }

    /// <summary>Gets the control-file key, which is also the parameter's name (for example <c>spin</c>).</summary>
    public string Key { get; }

    /// <summary>Gets the CLI flag (for example <c>--spin</c>).</summary>
    public string Flag { get; }

    /// <summary>Gets other flags that mean the same (for example the 2015 field names).</summary>
    public IReadOnlyList<string> Aliases { get; }

    /// <summary>Gets the unit, or empty.</summary>
    public string Unit { get; }

    /// <summary>Gets the accepted range, as text.</summary>
    public string Range { get; }

    /// <summary>Gets the help text.</summary>
    public string Help { get; }

    /// <summary>Gets where the parameter may be given.</summary>
    public ParameterUse Use { get; }

    /// <summary>Gets a value indicating whether the flag takes no value (a switch; in a file: true or false).</summary>
    public abstract bool IsSwitch { get; }

    /// <summary>Gets the type of the value (a nullable type where a word such as ISCO or auto stands for the default).</summary>
    public abstract Type ValueType { get; }

    /// <summary>Gets the placeholder of the value in help (NUMBER, FILE, LIST, ...).</summary>
    public abstract string ValueName { get; }

    /// <summary>The default value as text.</summary>
    /// <returns>The text.</returns>
    public string DefaultText() => Format(new ParameterValues());

    /// <summary>The value in <paramref name="values"/> as text that <see cref="TryApply"/> reads back.</summary>
    /// <param name="values">The values.</param>
    /// <returns>The text.</returns>
    public abstract string Format(ParameterValues values);

    /// <summary>Parses text and sets the value; checks only the value's form (ranges are checked by <see cref="Parameters.Validate(ParameterValues)"/>).</summary>
    /// <param name="values">The values to change.</param>
    /// <param name="text">The text as given.</param>
    /// <returns>Null when read, else what is wrong.</returns>
    public abstract string? TryApply(ParameterValues values, string text);

    /// <summary>The value's own range check.</summary>
    /// <param name="values">The values.</param>
    /// <returns>Null when valid, else what is wrong.</returns>
    public abstract string? Check(ParameterValues values);
}

/// <summary>A parameter of value type <typeparamref name="T"/>.</summary>
/// <typeparam name="T">The value's type.</typeparam>
public sealed class Parameter<T> : Parameter
{
    private readonly Func<ParameterValues, T> _get;
    private readonly Action<ParameterValues, T> _set;
    private readonly Func<string, (T Value, string? Error)> _parse;
    private readonly Func<T, string> _format;
    private readonly Func<T, string?> _check;

    internal Parameter(
        string key,
        string flag,
        string unit,
        string range,
        string help,
        ParameterUse use,
        string valueName,
        Func<ParameterValues, T> get,
        Action<ParameterValues, T> set,
        Func<string, (T, string?)> parse,
        Func<T, string> format,
        Func<T, string?> check,
        params string[] aliases)
        : base(key, flag, unit, range, help, use, aliases)
    {
        ValueName = valueName;
        _get = get;
        _set = set;
        _parse = parse;
        _format = format;
        _check = check;
    }

    /// <inheritdoc />
    public override bool IsSwitch => typeof(T) == typeof(bool);

    /// <inheritdoc />
    public override Type ValueType => typeof(T);

    /// <inheritdoc />
    public override string ValueName { get; }

    /// <summary>The value.</summary>
    /// <param name="values">The values.</param>
    /// <returns>This parameter's value.</returns>
    public T Get(ParameterValues values) => _get(values);

    /// <summary>Sets the value (unchecked: <see cref="Parameters.Validate(ParameterValues)"/> checks it).</summary>
    /// <param name="values">The values to change.</param>
    /// <param name="value">The value.</param>
    public void Set(ParameterValues values, T value) => _set(values, value);

    /// <inheritdoc />
    public override string Format(ParameterValues values) => _format(_get(values));

    /// <inheritdoc />
    public override string? TryApply(ParameterValues values, string text)
    {
        ArgumentNullException.ThrowIfNull(values);
        ArgumentNullException.ThrowIfNull(text);
        (T value, string? error) = _parse(text.Trim());
        if (error is not null)
        {
            return error;
        }

        _set(values, value);
        return null;
    }

    /// <inheritdoc />
    public override string? Check(ParameterValues values) => _check(_get(values));
}

/// <summary>The table of every scene and render parameter, and the one validation of a whole scene.</summary>
/// <remarks>
/// Validation is order-free: values are read first (each only for its form), then <see cref="Validate(ParameterValues)"/> checks the
/// whole scene once, every parameter's own range in table order, then the rules that join parameters (the camera
/// outside the horizon, the disc's edges in order, the 2015 framing below 180 degrees). The first problem in that
/// fixed order is reported, so the answer never depends on the order the settings were given in.
/// </remarks>
public static class Parameters
{
    private static readonly CultureInfo s_inv = CultureInfo.InvariantCulture;

    /// <summary>Gets the camera's radius.</summary>
    public static Parameter<double> Distance { get; } = Number(
        "distance", "--distance", "M", "outside the horizon, at most 1e12", "The camera's Boyer-Lindquist radius r (2015: ViewDistance).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.ViewDistance, (v, x) => v.Scene = v.Scene with { ViewDistance = x }, x => x > 0 ? null : "must be a finite radius > 0", "--view-distance");

    /// <summary>Gets the camera's polar angle.</summary>
    public static Parameter<double> Inclination { get; } = Number(
        "inclination", "--inclination", "degrees", "0 to 180", "The camera's polar angle from the spin axis; 90 is edge-on (2015: ViewInclination).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.ViewInclination, (v, x) => v.Scene = v.Scene with { ViewInclination = x }, RayRequest.CheckInclination, "--view-inclination");

    /// <summary>Gets the camera's azimuth.</summary>
    public static Parameter<double> ViewAngle { get; } = Number(
        "viewAngle", "--view-angle", "degrees", "-1e6 to 1e6", "The camera's azimuth (2015: ViewAngle).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.ViewAngle, (v, x) => v.Scene = v.Scene with { ViewAngle = x }, CheckAngle);

    /// <summary>Gets the camera's roll.</summary>
    public static Parameter<double> CameraTilt { get; } = Number(
        "cameraTilt", "--camera-tilt", "degrees", "-1e6 to 1e6", "Roll of the camera about its line of sight (2015: CameraTilt).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.CameraTilt, (v, x) => v.Scene = v.Scene with { CameraTilt = x }, CheckAngle);

    /// <summary>Gets the camera's sideways look.</summary>
    public static Parameter<double> CameraYaw { get; } = Number(
        "cameraYaw", "--camera-yaw", "image widths", "-10 to 10", "Look sideways, in fractions of the image width (2015: CameraYaw).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.CameraYaw, (v, x) => v.Scene = v.Scene with { CameraYaw = x }, x => Math.Abs(x) <= 10 ? null : "must be a number of image widths in [-10, 10]");

    /// <summary>Gets the 2015 inverse zoom.</summary>
    public static Parameter<double> CameraAperture { get; } = Number(
        "cameraAperture", "--camera-aperture", "", "> 0, field below 180 degrees", "Inverse zoom of the 2015 framing: horizontal half-angle 0.02 * distance / aperture radians. Used when --fov is 0.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path,
        v => v.Scene.CameraAperture, (v, x) => v.Scene = v.Scene with { CameraAperture = x }, x => x > 0 ? null : "must be > 0");

    /// <summary>Gets the field of view.</summary>
    public static Parameter<double?> FieldOfView { get; } = new(
        "fov", "--fov", "degrees", "0 (use the aperture), or above 0 and below 180", "Horizontal field of view; 0 uses the 2015 framing of --camera-aperture.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile | ParameterUse.Path, "DEGREES",
        v => v.Scene.FieldOfView, (v, x) => v.Scene = v.Scene with { FieldOfView = x },
        t => ParseNumber(t) is (double x, null) ? (x == 0 ? null : x, null) : (null, NumberError(t)),
        x => FormatNumber(x ?? 0),
        x => x is not double fov || (fov > 0 && fov < 180) ? null : "must be a number of degrees in (0, 180), or 0 for the aperture");

    /// <summary>Gets the aperture framing: the angle (ours) or its tangent (2015).</summary>
    public static Parameter<ApertureFraming> Framing { get; } = new(
        "framing", "--framing", "", "angle or 2015", "How --camera-aperture frames: 'angle' puts 0.02 * distance / aperture radians at the image edge; '2015' makes that the tangent of the angle, as the 2015 program did (a 3-6 % narrower field along its path).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile, "FRAMING",
        v => v.Scene.Framing2015 ? ApertureFraming.Tangent2015 : ApertureFraming.Angle, (v, x) => v.Scene = v.Scene with { Framing2015 = x == ApertureFraming.Tangent2015 },
        t => t.Equals("2015", StringComparison.Ordinal) ? (ApertureFraming.Tangent2015, null) : t.Equals("angle", StringComparison.OrdinalIgnoreCase) ? (ApertureFraming.Angle, null) : (ApertureFraming.Angle, $"expected angle or 2015, not '{t}'"),
        x => x == ApertureFraming.Tangent2015 ? "2015" : "angle",
        _ => null);

    /// <summary>Gets the Fixed path's turning rate.</summary>
    public static Parameter<double> ViewAngleRate { get; } = Number(
        "viewAngleRate", "--view-angle-rate", "degrees/s", "-1e4 to 1e4", "The Fixed camera path turns the camera's azimuth this fast (0: a still camera).", ParameterUse.ControlFile,
        v => v.Scene.ViewAngleRate, (v, x) => v.Scene = v.Scene with { ViewAngleRate = x }, x => Math.Abs(x) <= 1e4 ? null : "must be a number of degrees per second from -1e4 to 1e4");

    /// <summary>Gets the naming of a control file's frames.</summary>
    public static Parameter<FrameNaming> FrameNames { get; } = new(
        "frameNames", "--frame-names", "", "frame or render", "Names of the frame PNGs: 'frame' (frame00057.png) or 'render' (render_00057.png, as in 2015).", ParameterUse.ControlFile, "NAMING",
        v => v.FrameNames, (v, x) => v.FrameNames = x,
        t => t.Equals("frame", StringComparison.OrdinalIgnoreCase) ? (FrameNaming.Frame, null) : t.Equals("render", StringComparison.OrdinalIgnoreCase) ? (FrameNaming.Render, null) : (FrameNaming.Frame, $"expected frame or render, not '{t}'"),
        x => x == FrameNaming.Render ? "render" : "frame",
        _ => null);

    /// <summary>Gets the spin.</summary>
    public static Parameter<double> Spin { get; } = Number(
        "spin", "--spin", "M", "-1 < a < 1", "Spin a of the hole; negative: it turns toward -phi.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile,
        v => v.Scene.Spin, (v, x) => v.Scene = v.Scene with { Spin = x }, Kerr.ValidateSpin);

    /// <summary>Gets the disc's inner radius.</summary>
    public static Parameter<double?> DiscInner { get; } = new(
        "discInner", "--disc-inner", "M", ">= 0, below the outer radius", "Disc inner radius (default: the ISCO of the disc's sense of rotation).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile, "RADIUS",
        v => v.Scene.DiscInner, (v, x) => v.Scene = v.Scene with { DiscInner = x },
        t => ParseNumber(t) is (double x, null) ? (x, null) : (null, NumberError(t)),
        x => x is double r ? FormatNumber(r) : "ISCO",
        x => x is not double r || (double.IsFinite(r) && r >= 0) ? null : "must be a finite radius >= 0");

    /// <summary>Gets the disc's outer radius.</summary>
    public static Parameter<double> DiscOuter { get; } = Number(
        "discOuter", "--disc-outer", "M", ">= 0, at most 1e12", "Disc outer radius.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile,
        v => v.Scene.DiscOuter, (v, x) => v.Scene = v.Scene with { DiscOuter = x }, x => x >= 0 && x <= RayRequest.MaxDistance ? null : "must be a finite radius from 0 to 1e12");

    /// <summary>Gets the disc's sense of rotation.</summary>
    public static Parameter<bool> CounterRotating { get; } = new(
        "counterRotating", "--counter-rotating", "", "true or false", "The disc orbits against the hole's rotation (its default inner edge is then the retrograde ISCO).", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile, "BOOL",
        v => v.Scene.CounterRotatingDisc, (v, x) => v.Scene = v.Scene with { CounterRotatingDisc = x },
        t => bool.TryParse(t, out bool b) ? (b, null) : (false, $"expected true or false, not '{t}'"),
        x => x ? "true" : "false",
        _ => null);

    /// <summary>Gets the effects.</summary>
    public static Parameter<Effects> EffectList { get; } = new(
        "effects", "--effects", "", string.Join(", ", EffectNames.Names) + " or none", "Comma-separated effects; effects that are off cost nothing.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile, "LIST",
        v => v.Scene.Effects, (v, x) => v.Scene = v.Scene with { Effects = x },
        t => EffectNames.TryParse(t, out Effects e, out string? error) ? (e, null) : (Effects.None, error),
        EffectNames.Format,
        _ => null);

    /// <summary>Gets the blackbody disc's temperature.</summary>
    public static Parameter<double> DiscTemperature { get; } = Number(
        "discTemperature", "--disc-temperature", "K", "500 to 1e6", "Blackbody style: temperature of the disc's hottest ring.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile,
        v => v.Scene.DiscTemperature, (v, x) => v.Scene = v.Scene with { DiscTemperature = x }, x => x >= 500 && x <= 1e6 ? null : "must be in [500, 1e6] kelvin");

    /// <summary>Gets the sky texture.</summary>
    public static Parameter<string?> SkyTexture { get; } = Text(
        "skyTexture", "--sky-texture", "Equirectangular sky image (default: textures/sky.png, from the Hipparcos-derived catalogue). In a control file, relative to its folder.",
        v => v.Scene.SkyTexture, (v, x) => v.Scene = v.Scene with { SkyTexture = x });

    /// <summary>Gets the disc texture.</summary>
    public static Parameter<string?> DiscTexture { get; } = Text(
        "discTexture", "--disc-texture", "Disc image: x is the azimuth, y the radius from inner (top) to outer (bottom) edge (default: textures/disc.png). In a control file, relative to its folder.",
        v => v.Scene.DiscTexture, (v, x) => v.Scene = v.Scene with { DiscTexture = x });

    /// <summary>Gets the integrator tolerance.</summary>
    public static Parameter<double?> Tolerance { get; } = new(
        "tolerance", "--tolerance", "", FormattableString.Invariant($"auto, or {TraceSettings.MinTolerance:R} to {TraceSettings.MaxTolerance:R}"), "Absolute and relative tolerance of the Cash-Karp step control; auto (the default) takes it from the frame's pixel size, so that no ray lands more than a tenth of a pixel from where it should.", ParameterUse.Still | ParameterUse.ControlFile | ParameterUse.SceneFile, "NUMBER",
        v => v.Scene.Tolerance, (v, x) => v.Scene = v.Scene with { Tolerance = x },
        t => t.Equals("auto", StringComparison.OrdinalIgnoreCase) ? (null, null) : ParseNumber(t) is (double x, null) ? (x, null) : (null, NumberError(t)),
        x => x is double t ? FormatNumber(t) : "auto",
        x => x is not double t ? null : double.IsFinite(t) ? TraceSettings.CheckTolerance(t) : "must be a finite number");

    /// <summary>Gets the step budget.</summary>
    public static Parameter<int> MaxSteps { get; } = Whole(
        "maxSteps", "--max-steps", "", ">= 1", "Step budget per ray; a ray that needs more is drawn magenta and reported.", ParameterUse.Still | ParameterUse.ControlFile,
        v => v.Render.MaxSteps, (v, x) => v.Render = v.Render with { MaxSteps = x }, TraceSettings.CheckMaxSteps);

    /// <summary>Gets the image width.</summary>
    public static Parameter<int> Width { get; } = Whole(
        "width", "--width", "pixels", FormattableString.Invariant($">= 1, at most {RenderSettings.MaxPixels} pixels in all"), "Image width. (A control file gives the size on its third line.)", ParameterUse.Still,
        v => v.Render.Width, (v, x) => v.Render = v.Render with { Width = x }, x => x >= 1 ? null : "must be at least 1");

    /// <summary>Gets the image height.</summary>
    public static Parameter<int> Height { get; } = Whole(
        "height", "--height", "pixels", FormattableString.Invariant($">= 1, at most {RenderSettings.MaxPixels} pixels in all"), "Image height.", ParameterUse.Still,
        v => v.Render.Height, (v, x) => v.Render = v.Render with { Height = x }, x => x >= 1 ? null : "must be at least 1");

    /// <summary>Gets the quality mode.</summary>
    public static Parameter<QualityMode> Quality { get; } = new(
        "quality", "--quality", "", "Low, Medium, High, UltraHigh", "Low: 1 ray per 4x4 block; Medium: per pixel where blocks differ; High: Medium plus 2x2 supersampling of edges; UltraHigh: 16 rays per pixel. (A control file gives it on its fifth line.)", ParameterUse.Still, "MODE",
        v => v.Render.Quality, (v, x) => v.Render = v.Render with { Quality = x },
        ParseQuality, x => x.ToString(), _ => null);

    /// <summary>Gets the quality modes' colour threshold.</summary>
    public static Parameter<double> Threshold { get; } = Number(
        "threshold", "--threshold", "", "0 to 1", "Largest per-channel difference of sqrt(linear light) (close to perceptual sRGB steps) that Medium and High treat as the same colour.", ParameterUse.Still | ParameterUse.ControlFile,
        v => v.Render.Threshold, (v, x) => v.Render = v.Render with { Threshold = x }, x => x >= 0 && x <= 1 ? null : "must be in [0, 1]");

    /// <summary>Gets the thread count.</summary>
    public static Parameter<int> Threads { get; } = Whole(
        "threads", "--threads", "", FormattableString.Invariant($"0 (all cores) to {RenderSettings.MaxThreads}"), "Threads; 0 means all cores. Results do not depend on it.", ParameterUse.Still,
        v => v.Render.Threads, (v, x) => v.Render = v.Render with { Threads = x }, RenderSettings.CheckThreads);

    /// <summary>Gets every parameter, in the order problems are reported.</summary>
    public static IReadOnlyList<Parameter> All { get; } =
    [
        Distance, Inclination, ViewAngle, CameraTilt, CameraYaw, CameraAperture, FieldOfView, Framing, ViewAngleRate, Spin,
        DiscInner, DiscOuter, CounterRotating, EffectList, DiscTemperature, SkyTexture, DiscTexture, Tolerance, MaxSteps,
        Width, Height, Quality, Threshold, Threads, FrameNames,
    ];

    /// <summary>Finds a parameter by its control-file key (exact, as keys are case-sensitive).</summary>
    /// <param name="key">The key.</param>
    /// <returns>The parameter, or null.</returns>
    public static Parameter? ByKey(string key) => All.FirstOrDefault(p => p.Key == key);

    /// <summary>
    /// The known name nearest a misspelt one, for "did you mean": by Damerau-Levenshtein distance ignoring case (a
    /// swapped pair of letters counts once), at most a third of the name's length and at most 3 edits away.
    /// </summary>
    /// <param name="name">The name given.</param>
    /// <param name="known">The names that would have been understood.</param>
    /// <returns>The nearest, or null when none is near.</returns>
    public static string? DidYouMean(string name, IEnumerable<string> known)
    {
        ArgumentNullException.ThrowIfNull(name);
        ArgumentNullException.ThrowIfNull(known);
        if (name.TrimStart('-').Length < 3)
        {
            return null; // one or two letters are near everything
        }

        string? best = null;
        int bestDistance = Math.Min(3, Math.Max(1, name.TrimStart('-').Length / 3)) + 1;
        foreach (string candidate in known)
        {
            int d = EditDistance(name.ToUpperInvariant(), candidate.ToUpperInvariant());
            if (d < bestDistance)
            {
                (best, bestDistance) = (candidate, d);
            }
        }

        return best;
    }

    /// <summary>Optimal string alignment distance: insertions, deletions, substitutions and adjacent swaps.</summary>
    private static int EditDistance(string a, string b)
    {
        int[,] d = new int[a.Length + 1, b.Length + 1];
        for (int i = 0; i <= a.Length; i++)
        {
            d[i, 0] = i;
        }

        for (int j = 0; j <= b.Length; j++)
        {
            d[0, j] = j;
        }

        for (int i = 1; i <= a.Length; i++)
        {
            for (int j = 1; j <= b.Length; j++)
            {
                int cost = a[i - 1] == b[j - 1] ? 0 : 1;
                d[i, j] = Math.Min(Math.Min(d[i - 1, j] + 1, d[i, j - 1] + 1), d[i - 1, j - 1] + cost);
                if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                {
                    d[i, j] = Math.Min(d[i, j], d[i - 2, j - 2] + 1);
                }
            }
        }

        return d[a.Length, b.Length];
    }

    /// <summary>The keys a control file may set.</summary>
    /// <returns>The keys, in table order.</returns>
    public static IEnumerable<string> ControlFileKeys() => All.Where(p => (p.Use & ParameterUse.ControlFile) != 0).Select(p => p.Key);

    /// <summary>
    /// Checks a whole scene and its render settings once: each parameter's own range in table order, then the rules
    /// that join parameters. The first problem is returned.
    /// </summary>
    /// <param name="values">The values.</param>
    /// <returns>Null when the frame can be rendered.</returns>
    public static ParameterProblem? Validate(ParameterValues values)
    {
        ArgumentNullException.ThrowIfNull(values);
        foreach (Parameter p in All)
        {
            if (p.Check(values) is string message)
            {
                return new ParameterProblem(p, message);
            }
        }

        SceneDescription scene = values.Scene;
        if (RayRequest.CheckDistance(scene.Spin, scene.ViewDistance, TraceSettings.Default) is string distance)
        {
            return new ParameterProblem(Distance, distance, Spin);
        }

        if (scene.FieldOfView is null && !scene.Framing2015 && !(scene.HalfFieldOfView < Math.PI / 2))
        {
            return new ParameterProblem(CameraAperture, "must give a field of view below 180 degrees (0.02 * distance / aperture < pi/2)", Distance, FieldOfView);
        }

        if ((scene.Effects & Effects.Disc) != 0 && TraceBounds.CheckDisc(scene.EffectiveDiscInner, scene.DiscOuter) is string disc)
        {
            return new ParameterProblem(DiscInner, disc, DiscOuter, Spin, CounterRotating, EffectList);
        }

        if ((long)values.Render.Width * values.Render.Height > RenderSettings.MaxPixels)
        {
            return new ParameterProblem(Width, FormattableString.Invariant($"width x height must be at most {RenderSettings.MaxPixels} pixels"), Height);
        }

        return null;
    }

    /// <summary>Checks a scene with default render settings.</summary>
    /// <param name="scene">The scene.</param>
    /// <returns>Null when valid.</returns>
    public static ParameterProblem? Validate(SceneDescription scene) => Validate(new ParameterValues { Scene = scene });

    /// <summary>The README's option table, made from this table (a test keeps the README in step).</summary>
    /// <returns>Markdown.</returns>
    public static string MarkdownTable()
    {
        var text = new StringBuilder();
        text.Append("| key (control file) | flag of `still` | unit | default | range | where | meaning |\n");
        text.Append("|---|---|---|---|---|---|---|\n");
        foreach (Parameter p in All)
        {
            string flags = string.Join(", ", new[] { p.Flag }.Concat(p.Aliases).Select(f => "`" + f + "`"));
            string where = (p.Use & (ParameterUse.Still | ParameterUse.ControlFile)) switch
            {
                ParameterUse.Still | ParameterUse.ControlFile => "still, control file",
                ParameterUse.ControlFile => "control file",
                _ => "still",
            };
            if ((p.Use & ParameterUse.Path) != 0)
            {
                where += "; camera path";
            }

            text.Append(s_inv, $"| `{p.Key}` | {flags} | {p.Unit} | {Escape(p.DefaultText())} | {Escape(p.Range)} | {where} | {Escape(p.Help)} |\n");
        }

        return text.ToString();
    }

    /// <summary>Angles of any number of turns, up to a million degrees: beyond that, reducing them to a turn loses the digits a pixel needs.</summary>
    private static string? CheckAngle(double degrees) => Math.Abs(degrees) <= 1e6 ? null : "must be a number of degrees from -1e6 to 1e6";

    private static string Escape(string text) => text.Replace("|", "\\|", StringComparison.Ordinal);

    private static Parameter<double> Number(string key, string flag, string unit, string range, string help, ParameterUse use, Func<ParameterValues, double> get, Action<ParameterValues, double> set, Func<double, string?> check, params string[] aliases) =>
        new(key, flag, unit, range, help, use, "NUMBER", get, set,
            t => ParseNumber(t) is (double x, null) ? (x, null) : (0, NumberError(t)),
            FormatNumber,
            x => double.IsFinite(x) ? check(x) : "must be a finite number",
            aliases);

    private static Parameter<int> Whole(string key, string flag, string unit, string range, string help, ParameterUse use, Func<ParameterValues, int> get, Action<ParameterValues, int> set, Func<int, string?> check) =>
        new(key, flag, unit, range, help, use, "N", get, set,
            t => int.TryParse(t, NumberStyles.AllowLeadingSign, s_inv, out int x) ? (x, null) : (0, $"expected a whole number, not '{t}'"),
            x => x.ToString(s_inv),
            check);

    private static Parameter<string?> Text(string key, string flag, string help, Func<ParameterValues, string?> get, Action<ParameterValues, string?> set) =>
        new(key, flag, "", "an image file", help, ParameterUse.Still | ParameterUse.ControlFile, "FILE", get, set,
            t => t.Length > 0 ? (t, null) : (null, "expected a file name"),
            x => x ?? "shipped",
            _ => null);

    private static (double? Value, string? Error) ParseNumber(string text) =>
        double.TryParse(text, NumberStyles.Float, s_inv, out double x) ? (x, null) : (null, NumberError(text));

    private static string NumberError(string text) => $"expected a number, not '{text}'";

    private static string FormatNumber(double x) => x.ToString("R", s_inv);

    private static (QualityMode, string?) ParseQuality(string text) =>
        Enum.TryParse(text, ignoreCase: true, out QualityMode q) && Enum.IsDefined(q) && text.Length > 0 && !char.IsDigit(text[0]) && text[0] != '-'
            ? (q, null)
            : (QualityMode.High, $"expected a quality (Low, Medium, High, UltraHigh), not '{text}'");
}
