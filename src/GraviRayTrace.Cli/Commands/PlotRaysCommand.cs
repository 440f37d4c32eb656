using System.CommandLine;
using System.Globalization;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Cli.Reports;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray plot-rays</c>: the 2015 article's ray diagrams, as PNG and the CSV behind it.</summary>
public sealed class PlotRaysCommand : Command
{
    private static readonly SceneDescription s_defaults = new();

    /// <summary>Creates the command.</summary>
    public PlotRaysCommand()
        : base("plot-rays", "Draw a fan of rays in the plane through the spin axis and the camera, with the horizon, ergosphere, photon orbits and disc.")
    {
        foreach (Option option in new Option[] { SpinOption, DistanceOption, InclinationOption, RaysOption, BetaMaxOption, DiscInnerOption, DiscOuterOption, NoDiscOption, ExtentOption, OutputOption })
        {
            Options.Add(option);
        }

        SetAction(Execute);
    }

    /// <summary>Gets --spin.</summary>
    public Option<double> SpinOption { get; } = ParameterOptions.Number(Parameters.Spin, SceneDescription.DefaultSpin);

    /// <summary>Gets --distance.</summary>
    public Option<double> DistanceOption { get; } = ParameterOptions.Number(Parameters.Distance, s_defaults.ViewDistance, "Here where the fan starts.");

    /// <summary>Gets --inclination.</summary>
    public Option<double> InclinationOption { get; } = ParameterOptions.Number(Parameters.Inclination, s_defaults.ViewInclination);

    /// <summary>Gets --rays.</summary>
    public Option<int> RaysOption { get; } = new("--rays") { Description = "Rays in the fan.", DefaultValueFactory = _ => 31 };

    /// <summary>Gets --beta-max.</summary>
    public Option<double> BetaMaxOption { get; } = new("--beta-max") { Description = "The fan spans image-plane beta from -B to B (M), alpha = 0.", DefaultValueFactory = _ => 12.0 };

    /// <summary>Gets --disc-inner.</summary>
    public Option<double?> DiscInnerOption { get; } = ParameterOptions.OptionalNumber(Parameters.DiscInner, "the prograde ISCO");

    /// <summary>Gets --disc-outer.</summary>
    public Option<double> DiscOuterOption { get; } = ParameterOptions.Number(Parameters.DiscOuter, s_defaults.DiscOuter);

    /// <summary>Gets --no-disc.</summary>
    public Option<bool> NoDiscOption { get; } = new("--no-disc") { Description = "No disc: every ray escapes or falls in." };

    /// <summary>Gets --extent.</summary>
    public Option<double> ExtentOption { get; } = new("--extent") { Description = "Half-width of the plotted region, M (default: 1.2 times the distance, at most 60).", DefaultValueFactory = _ => 0.0 };

    /// <summary>Gets --output.</summary>
    public Option<FileInfo> OutputOption { get; } = new("--output", "-o") { Description = "PNG to write; the CSV of the points goes beside it. Only regular files are replaced (never a folder, link, FIFO or device).", DefaultValueFactory = _ => new FileInfo("rays.png"), HelpName = "FILE.png" };

    private int Execute(ParseResult parse)
    {
        Charts.EnsureAvailable();
        var settings = new RayFanSettings(
            parse.GetValue(SpinOption),
            parse.GetValue(DistanceOption),
            parse.GetValue(InclinationOption),
            parse.GetValue(RaysOption),
            parse.GetValue(BetaMaxOption),
            parse.GetValue(DiscInnerOption),
            parse.GetValue(NoDiscOption) ? null : parse.GetValue(DiscOuterOption));
        if (Kerr.ValidateSpin(settings.Spin) is string spinError)
        {
            throw new UsageException("--spin: " + spinError);
        }

        if (settings.Rays is < 1 or > 1000)
        {
            throw new UsageException("--rays: must be from 1 to 1000");
        }

        if (!(double.IsFinite(settings.BetaMax) && settings.BetaMax > 0))
        {
            throw new UsageException("--beta-max: must be a finite number of M above 0");
        }

        if (parse.GetValue(ExtentOption) is double extentValue && !(double.IsFinite(extentValue) && extentValue >= 0))
        {
            throw new UsageException("--extent: must be a finite number of M, 0 for the default");
        }

        if (new Tracing.RayRequest(settings.Spin, settings.Distance, settings.Inclination, 0, 0).Validate(Tracing.TraceSettings.Default) is { Field: "distance" or "inclination" } problem)
        {
            throw new UsageException($"--{problem.Field}: {problem.Message}");
        }

        FileInfo png = parse.GetValue(OutputOption)!;
        OutputFiles.Check("--output", png);
        OutputFiles.Check("--output (the CSV beside it)", new FileInfo(Path.ChangeExtension(png.FullName, ".csv")));

        var rays = RayFan.Trace(settings);
        double extent = parse.GetValue(ExtentOption) is double e && e > 0 ? e : System.Math.Min(60, 1.2 * settings.Distance);
        Charts.RayFanDiagram(settings, rays, extent, png.FullName);
        string csv = Path.ChangeExtension(png.FullName, ".csv");
        AtomicFile.WriteAllText(csv, RayFan.ToCsv(rays));
        string counts = string.Join(", ", rays.GroupBy(r => Tracing.RayJson.OutcomeName(r.Result.Outcome)).Select(g => string.Create(CultureInfo.InvariantCulture, $"{g.Count()} {g.Key}")));
        parse.InvocationConfiguration.Output.WriteLine($"{png.FullName}: {Words.Plural(rays.Count, "ray")} ({counts}); points in {csv}");
        return GravirayCli.ExitOk;
    }
}
