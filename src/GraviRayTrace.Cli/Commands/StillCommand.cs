using System;
using System.Linq;
using System.CommandLine;
using System.Globalization;
using System.IO;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray still</c>: renders one frame of a scene to PNG. With no options it renders the default scene
/// (spin 0.9, camera at r = 30, inclination 80, disc ISCO..20, sky and disc). Every SceneDescription field is an
/// option; <c>--scene NAME --frame N --fps F</c> takes the camera from a scene generator's path instead.
/// </summary>
public sealed class StillCommand : Command
{
    private static readonly SceneDescription s_defaults = new();

    /// <summary>Creates the command.</summary>
    public StillCommand()
        : base("still", "Render one frame of a scene to PNG (with no options: the default scene).")
    {
        foreach (Option option in new Option[]
        {
            OutputOption, WidthOption, HeightOption, QualityOption, ThresholdOption, ThreadsOption,
            ViewDistanceOption, ViewInclinationOption, ViewAngleOption, CameraTiltOption, CameraApertureOption, CameraYawOption,
            FieldOfViewOption, SpinOption, DiscInnerOption, DiscOuterOption, CounterRotatingOption, SkyTextureOption,
            DiscTextureOption, EffectsOption, DiscTemperatureOption, ToleranceOption, SceneOption, FrameOption, FpsOption,
        })
        {
            Options.Add(option);
        }

        SetAction(Execute);
    }

    /// <summary>Gets --output.</summary>
    public Option<FileInfo> OutputOption { get; } = new("--output", "-o") { Description = "PNG file to write (written to a temporary file, then renamed into place).", DefaultValueFactory = _ => new FileInfo("still.png"), HelpName = "FILE.png" };

    /// <summary>Gets --width.</summary>
    public Option<int> WidthOption { get; } = new("--width") { Description = "Image width in pixels.", DefaultValueFactory = _ => 640 };

    /// <summary>Gets --height.</summary>
    public Option<int> HeightOption { get; } = new("--height") { Description = "Image height in pixels.", DefaultValueFactory = _ => 480 };

    /// <summary>Gets --quality.</summary>
    public Option<QualityMode> QualityOption { get; } = new("--quality") { Description = "Low (1 ray per 4x4 block), Medium (per pixel where blocks differ), High (Medium plus 2x2 supersampling of edges), UltraHigh (16 rays per pixel).", DefaultValueFactory = _ => QualityMode.High };

    /// <summary>Gets --threshold.</summary>
    public Option<double> ThresholdOption { get; } = new("--threshold") { Description = "Largest per-channel difference of sqrt(linear light), 0..1 (close to perceptual sRGB steps), that Medium and High treat as the same colour.", DefaultValueFactory = _ => RenderSettings.DefaultThreshold };

    /// <summary>Gets --threads.</summary>
    public Option<int> ThreadsOption { get; } = new("--threads") { Description = "Threads (0: all cores). The image does not depend on it.", DefaultValueFactory = _ => 0 };

    /// <summary>Gets --view-distance.</summary>
    public Option<double> ViewDistanceOption { get; } = new("--view-distance") { Description = "ViewDistance: the camera's Boyer-Lindquist radius r, in M.", DefaultValueFactory = _ => s_defaults.ViewDistance };

    /// <summary>Gets --view-inclination.</summary>
    public Option<double> ViewInclinationOption { get; } = new("--view-inclination") { Description = "ViewInclination: the camera's polar angle from the spin axis, degrees (90 is edge-on).", DefaultValueFactory = _ => s_defaults.ViewInclination };

    /// <summary>Gets --view-angle.</summary>
    public Option<double> ViewAngleOption { get; } = new("--view-angle") { Description = "ViewAngle: the camera's azimuth, degrees.", DefaultValueFactory = _ => s_defaults.ViewAngle };

    /// <summary>Gets --camera-tilt.</summary>
    public Option<double> CameraTiltOption { get; } = new("--camera-tilt") { Description = "CameraTilt: roll of the camera about its line of sight, degrees.", DefaultValueFactory = _ => s_defaults.CameraTilt };

    /// <summary>Gets --camera-aperture.</summary>
    public Option<double> CameraApertureOption { get; } = new("--camera-aperture") { Description = "CameraAperture: inverse zoom; horizontal half-angle 0.02 * ViewDistance / CameraAperture radians (the 2015 framing). Used when --fov is 0.", DefaultValueFactory = _ => s_defaults.CameraAperture };

    /// <summary>Gets --camera-yaw.</summary>
    public Option<double> CameraYawOption { get; } = new("--camera-yaw") { Description = "CameraYaw: look sideways, in fractions of the image width.", DefaultValueFactory = _ => s_defaults.CameraYaw };

    /// <summary>Gets --fov.</summary>
    public Option<double> FieldOfViewOption { get; } = new("--fov") { Description = "Horizontal field of view, degrees; 0 uses --camera-aperture instead.", DefaultValueFactory = _ => s_defaults.FieldOfView ?? 0 };

    /// <summary>Gets --spin.</summary>
    public Option<double> SpinOption { get; } = new("--spin") { Description = "Spin a of the hole, -1 < a < 1 (negative: it turns the other way).", DefaultValueFactory = _ => s_defaults.Spin };

    /// <summary>Gets --disc-inner.</summary>
    public Option<double?> DiscInnerOption { get; } = new("--disc-inner") { Description = "Disc inner radius, M (default: the ISCO of the disc's sense of rotation)." };

    /// <summary>Gets --disc-outer.</summary>
    public Option<double> DiscOuterOption { get; } = new("--disc-outer") { Description = "Disc outer radius, M.", DefaultValueFactory = _ => s_defaults.DiscOuter };

    /// <summary>Gets --counter-rotating.</summary>
    public Option<bool> CounterRotatingOption { get; } = new("--counter-rotating") { Description = "The disc orbits against the hole's rotation (its default inner edge is then the retrograde ISCO)." };

    /// <summary>Gets --sky-texture.</summary>
    public Option<FileInfo?> SkyTextureOption { get; } = new("--sky-texture") { Description = "Equirectangular sky image (default: textures/sky.png, made from the Hipparcos-derived catalogue).", HelpName = "FILE" };

    /// <summary>Gets --disc-texture.</summary>
    public Option<FileInfo?> DiscTextureOption { get; } = new("--disc-texture") { Description = "Disc image: x is the azimuth, y the radius from inner (top) to outer (bottom) edge (default: textures/disc.png).", HelpName = "FILE" };

    /// <summary>Gets --effects.</summary>
    public Option<string> EffectsOption { get; } = new("--effects") { Description = "Comma-separated effects: sky, disc, redshift, beaming, blackbody (or none). Effects that are off cost nothing.", DefaultValueFactory = _ => EffectNames.Format(s_defaults.Effects) };

    /// <summary>Gets --disc-temperature.</summary>
    public Option<double> DiscTemperatureOption { get; } = new("--disc-temperature") { Description = "Blackbody style: temperature of the disc's hottest ring, kelvin.", DefaultValueFactory = _ => s_defaults.DiscTemperature };

    /// <summary>Gets --tolerance.</summary>
    public Option<double> ToleranceOption { get; } = new("--tolerance") { Description = "Integrator tolerance, 1e-14 to 1e-2.", DefaultValueFactory = _ => s_defaults.Tolerance };

    /// <summary>Gets --scene.</summary>
    public Option<string?> SceneOption { get; } = new("--scene") { Description = "Take the camera from a scene generator's path (for example DefaultPath); needs --frame and --fps." };

    /// <summary>Gets --frame.</summary>
    public Option<int?> FrameOption { get; } = new("--frame") { Description = "Frame number on the --scene path." };

    /// <summary>Gets --fps.</summary>
    public Option<double> FpsOption { get; } = new("--fps") { Description = "Frames per second of the --scene path.", DefaultValueFactory = _ => 25.0 };

    /// <summary>Builds the scene the options describe (without validating it).</summary>
    /// <param name="parse">The parse result.</param>
    /// <returns>The scene.</returns>
    public SceneDescription SceneFrom(ParseResult parse)
    {
        ArgumentNullException.ThrowIfNull(parse);
        string effectsText = parse.GetValue(EffectsOption) ?? string.Empty;
        if (!EffectNames.TryParse(effectsText, out Effects effects, out string? effectError))
        {
            throw new UsageException("--effects: " + effectError);
        }

        double fov = parse.GetValue(FieldOfViewOption);
        var scene = new SceneDescription
        {
            ViewDistance = parse.GetValue(ViewDistanceOption),
            ViewInclination = parse.GetValue(ViewInclinationOption),
            ViewAngle = parse.GetValue(ViewAngleOption),
            CameraTilt = parse.GetValue(CameraTiltOption),
            CameraAperture = parse.GetValue(CameraApertureOption),
            CameraYaw = parse.GetValue(CameraYawOption),
            FieldOfView = fov == 0 ? null : fov,
            Spin = parse.GetValue(SpinOption),
            DiscInner = parse.GetValue(DiscInnerOption),
            DiscOuter = parse.GetValue(DiscOuterOption),
            CounterRotatingDisc = parse.GetValue(CounterRotatingOption),
            SkyTexture = parse.GetValue(SkyTextureOption)?.FullName,
            DiscTexture = parse.GetValue(DiscTextureOption)?.FullName,
            Effects = effects,
            DiscTemperature = parse.GetValue(DiscTemperatureOption),
            Tolerance = parse.GetValue(ToleranceOption),
        };

        string? sceneName = parse.GetValue(SceneOption);
        int? frame = parse.GetValue(FrameOption);
        if (sceneName is null)
        {
            return frame is null ? scene : throw new UsageException("--frame: needs --scene");
        }

        ISceneGenerator generator = SceneGenerators.Find(sceneName)
            ?? throw new UsageException($"--scene: unknown scene generator '{sceneName}' (known: {string.Join(", ", SceneGenerators.All.Select(g => g.Name))})");
        double fps = parse.GetValue(FpsOption);
        if (!(fps > 0) || !double.IsFinite(fps))
        {
            throw new UsageException("--fps: must be a number > 0");
        }

        if (frame is not int n || n < 0 || n >= generator.FrameCount(fps))
        {
            throw new UsageException($"--frame: {generator.Name} at {fps.ToString(CultureInfo.InvariantCulture)} fps has frames 0 to {generator.FrameCount(fps) - 1}");
        }

        return generator.Frame(scene, n, fps);
    }

    private static string FieldOption(string field) => field switch
    {
        "ViewDistance" => "--view-distance",
        "ViewInclination" => "--view-inclination",
        "ViewAngle" => "--view-angle",
        "CameraTilt" => "--camera-tilt",
        "CameraAperture" => "--camera-aperture",
        "CameraYaw" => "--camera-yaw",
        "FieldOfView" => "--fov",
        "Spin" => "--spin",
        "DiscInner" => "--disc-inner",
        "DiscOuter" => "--disc-outer",
        "DiscTemperature" => "--disc-temperature",
        "Tolerance" => "--tolerance",
        "size" => "--width/--height",
        _ => "--" + field,
    };

    private int Execute(ParseResult parse)
    {
        TextWriter output = parse.InvocationConfiguration.Output;
        SceneDescription scene = SceneFrom(parse);
        if (scene.Validate() is { } problem)
        {
            throw new UsageException($"{FieldOption(problem.Field)}: {problem.Message}");
        }

        var settings = new RenderSettings(parse.GetValue(WidthOption), parse.GetValue(HeightOption), parse.GetValue(QualityOption), parse.GetValue(ThresholdOption), parse.GetValue(ThreadsOption));
        if (settings.Validate() is { } settingsProblem)
        {
            throw new UsageException($"{FieldOption(settingsProblem.Field)}: {settingsProblem.Message}");
        }

        FileInfo target = parse.GetValue(OutputOption)!;
        if (target.Directory is { Exists: false } folder)
        {
            throw new UsageException($"--output: folder does not exist: {folder.FullName}");
        }

        (Texture? sky, Texture? disc) = LoadTextures(scene);
        var renderer = new FrameRenderer(scene, settings, sky, disc);
        Frame frame = renderer.Render();
        FrameImage.SavePng(frame, target.FullName);
        RenderReport report = frame.Report;
        output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{target.FullName}: {settings.Width}x{settings.Height} {settings.Quality}, {EffectNames.Format(scene.Effects)}; {report.Rays} rays ({report.RaysPerPixel:F2} per pixel), {report.Undetermined} undetermined, {report.Elapsed.TotalSeconds:F2} s ({report.Rays / report.Elapsed.TotalSeconds:F0} rays/s)"));
        foreach (BadPixel bad in report.BadPixels)
        {
            output.WriteLine($"undetermined pixel ({bad.X}, {bad.Y}), drawn magenta; re-trace it with: {bad.Request.ToCommandLine()}");
        }

        return GravirayCli.ExitOk;
    }

    private static (Texture? Sky, Texture? Disc) LoadTextures(SceneDescription scene)
    {
        try
        {
            return Textures.For(scene);
        }
        catch (TextureException e)
        {
            throw new UsageException(e.Message, e);
        }
    }
}

/// <summary>Where the shipped textures are: next to the executable (copied at build), else in textures/ of the working tree.</summary>
internal static class DefaultTextures
{
    public static string Sky => Find("sky.png");

    public static string Disc => Find("disc.png");

    private static string Find(string name)
    {
        string beside = Path.Combine(AppContext.BaseDirectory, "textures", name);
        if (File.Exists(beside))
        {
            return beside;
        }

        for (DirectoryInfo? d = new(Directory.GetCurrentDirectory()); d is not null; d = d.Parent)
        {
            string candidate = Path.Combine(d.FullName, "textures", name);
            if (File.Exists(candidate))
            {
                return candidate;
            }
        }

        return beside;
    }
}
