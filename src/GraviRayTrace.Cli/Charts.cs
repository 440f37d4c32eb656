using System;
using System.Collections.Generic;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Cli.Reports;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using ScottPlot;

namespace GraviRayTrace.Cli;

/// <summary>The report's charts and the ray diagrams, drawn by ScottPlot 5 and written atomically.</summary>
internal static class Charts
{
    /// <summary>Does nothing: this build draws charts (the worker build's stand-in refuses before any work).</summary>
    public static void EnsureAvailable()
    {
    }

    private static readonly Color[] s_palette = [Colors.C0, Colors.C1, Colors.C2, Colors.C3, Colors.C4, Colors.C5];

    /// <summary>Error against time, log-log, one curve per ray class.</summary>
    public static void RayErrorAgainstTime(AccuracyReport report, string path)
    {
        var plot = new Plot();
        int i = 0;
        foreach (IGrouping<string, RayRow> group in report.Rays.GroupBy(r => r.RayClass))
        {
            RayRow[] rows = group.Where(r => r.DirectionMedian > 0).ToArray();
            var scatter = plot.Add.Scatter(rows.Select(r => Math.Log10(r.SecondsPerRay * 1e6)).ToArray(), rows.Select(r => Math.Log10(r.DirectionMedian)).ToArray(), s_palette[i++ % s_palette.Length]);
            scatter.LegendText = group.Key;
        }

        LogAxes(plot, "time per ray (us)", "median escape-direction error (rad)");
        plot.Title("Rays: error against time (tolerance 1e-3 to 1e-12)");
        Save(plot, path);
    }

    /// <summary>Frame error against frame time, log-log, one curve per quality mode.</summary>
    public static void FrameErrorAgainstTime(AccuracyReport report, string path)
    {
        var plot = new Plot();
        int i = 0;
        foreach (IGrouping<QualityMode, ImageRow> group in report.Images.GroupBy(r => r.Quality))
        {
            ImageRow[] rows = group.Where(r => r.MeanColourDifference > 0).ToArray();
            var scatter = plot.Add.Scatter(rows.Select(r => Math.Log10(r.Seconds)).ToArray(), rows.Select(r => Math.Log10(r.MeanColourDifference)).ToArray(), s_palette[i++ % s_palette.Length]);
            scatter.LegendText = group.Key.ToString();
        }

        LogAxes(plot, "time per frame (s)", "mean colour difference from the reference");
        plot.Title("Frames: error against time, one curve per quality mode");
        Save(plot, path);
    }

    /// <summary>Time per frame per quality mode, at the tolerance nearest the default.</summary>
    public static void TimePerQuality(AccuracyReport report, string path)
    {
        var plot = new Plot();
        double tolerance = report.Images.Select(r => r.Tolerance).MinBy(t => Math.Abs(Math.Log10(t) - Math.Log10(TraceSettings.DefaultTolerance)));
        ImageRow[] rows = report.Images.Where(r => r.Tolerance == tolerance).OrderBy(r => r.Quality).ToArray();
        var bars = plot.Add.Bars(rows.Select(r => r.Seconds).ToArray());
        bars.Color = Colors.C0;
        plot.Axes.Bottom.SetTicks(Enumerable.Range(0, rows.Length).Select(i => (double)i).ToArray(), rows.Select(r => r.Quality.ToString()).ToArray());
        plot.Axes.Margins(bottom: 0);
        plot.YLabel("seconds per frame");
        plot.Title(FormattableString.Invariant($"Time per frame ({report.ImageSize.Width} x {report.ImageSize.Height}, tolerance {tolerance:0e0})"));
        Save(plot, path);
    }

    /// <summary>The ray diagram: the fan in x-z with horizon, ergosphere, photon orbits and disc.</summary>
    public static void RayFanDiagram(RayFanSettings settings, IReadOnlyList<FanRay> rays, double extent, string path)
    {
        var plot = new Plot();
        double a = settings.Spin;
        AddCurve(plot, RayFan.Curve(a, _ => Kerr.OuterHorizon(a)), Colors.Black, 2, "horizon", filled: true);
        AddCurve(plot, RayFan.Curve(a, theta => Kerr.Ergosphere(a, theta)), Colors.Purple, 1.5f, "ergosphere");
        (double inner, double outer) = RayFan.PhotonShell(a);
        AddCurve(plot, RayFan.Curve(a, _ => inner), Colors.Orange, 1, "photon orbits (pro/retrograde)", dashed: true);
        AddCurve(plot, RayFan.Curve(a, _ => outer), Colors.Orange, 1, null, dashed: true);
        if (settings.DiscOuter is double rout)
        {
            DiscInPlane(plot, a, settings.DiscInner ?? Kerr.Isco(a, true), rout);
        }

        bool[] labelled = new bool[4];
        foreach (FanRay ray in rays)
        {
            (Color colour, int index, string label) = ray.Result.Outcome switch
            {
                RayOutcome.Escaped => (Colors.SteelBlue, 0, "escapes"),
                RayOutcome.Horizon => (Colors.DimGray, 1, "falls in"),
                RayOutcome.Disc => (Colors.OrangeRed, 2, "hits the disc"),
                _ => (Colors.Magenta, 3, "undetermined"),
            };
            var line = plot.Add.ScatterLine(ray.Points.Select(p => p.X).ToArray(), ray.Points.Select(p => p.Z).ToArray(), colour);
            line.LineWidth = 1;
            if (!labelled[index])
            {
                line.LegendText = label;
                labelled[index] = true;
            }
        }

        plot.Axes.SetLimits(-extent, extent, -extent * 0.75, extent * 0.75);
        plot.Axes.SquareUnits();
        plot.XLabel("x = sqrt(r^2 + a^2) sin(theta) cos(phi)  (M)");
        plot.YLabel("z = r cos(theta)  (M)");
        plot.Title(FormattableString.Invariant($"Rays from a camera at r = {settings.Distance}, inclination {settings.Inclination} deg, a = {a}"));
        plot.ShowLegend(Alignment.UpperRight);
        Save(plot, path, 900, 700);
    }

    /// <summary>
    /// A camera path: distance, inclination, azimuth and field of view against time, and the track seen from above
    /// (x-y) and from the side (x-z), with the horizon and the disc, in one PNG of six panels.
    /// </summary>
    public static void CameraPath(IReadOnlyList<PathSample> samples, string title, string path)
    {
        double[] t = samples.Select(s => s.Seconds).ToArray();
        SceneDescription last = samples[^1].Scene;
        double a = last.Spin;
        var panels = new List<byte[]>
        {
            TimePanel(t, samples.Select(s => s.Scene.ViewDistance).ToArray(), "distance r (M)", title),
            TimePanel(t, samples.Select(s => s.Scene.ViewInclination).ToArray(), "inclination (deg; 90 = edge-on)", "inclination"),
            TimePanel(t, samples.Select(s => s.Scene.ViewAngle).ToArray(), "azimuth (deg)", "azimuth"),
            TimePanel(t, samples.Select(s => s.Scene.HalfFieldOfView * 360 / Math.PI).ToArray(), "horizontal field of view (deg)", "field of view"),
        };

        (double X, double Y, double Z)[] track = samples.Select(s =>
        {
            SceneDescription c = s.Scene;
            double rho = Math.Sqrt((c.ViewDistance * c.ViewDistance) + (c.Spin * c.Spin));
            double theta = c.ViewInclination * Math.PI / 180, phi = c.ViewAngle * Math.PI / 180;
            return (rho * Math.Sin(theta) * Math.Cos(phi), rho * Math.Sin(theta) * Math.Sin(phi), c.ViewDistance * Math.Cos(theta));
        }).ToArray();
        double horizon = Math.Sqrt((Kerr.OuterHorizon(a) * Kerr.OuterHorizon(a)) + (a * a));
        bool disc = (last.Effects & Effects.Disc) != 0;
        double inner = last.EffectiveDiscInner, outer = last.DiscOuter;

        var top = new Plot();
        if (disc)
        {
            AddCurve(top, Circle(Math.Sqrt((outer * outer) + (a * a))), Colors.DarkGoldenRod, 1.5f, "disc");
            AddCurve(top, Circle(Math.Sqrt((inner * inner) + (a * a))), Colors.DarkGoldenRod, 1.5f, null);
        }

        panels.Add(TrackPanel(top, track.Select(p => p.X).ToArray(), track.Select(p => p.Y).ToArray(), horizon, "y (M)", "track from above (spin axis out of the page)"));

        var side = new Plot();
        if (disc)
        {
            DiscInPlane(side, a, inner, outer);
        }

        panels.Add(TrackPanel(side, track.Select(p => p.X).ToArray(), track.Select(p => p.Z).ToArray(), horizon, "z (M, along the spin axis)", "track from the side"));

        using var sheet = new SixLabors.ImageSharp.Image<SixLabors.ImageSharp.PixelFormats.Rgb24>(1200, 1260, new SixLabors.ImageSharp.PixelFormats.Rgb24(255, 255, 255));
        for (int i = 0; i < panels.Count; i++)
        {
            using var panel = SixLabors.ImageSharp.Image.Load<SixLabors.ImageSharp.PixelFormats.Rgb24>(panels[i]);
            var at = new SixLabors.ImageSharp.Point((i % 2) * 600, (i / 2) * 420);
            SixLabors.ImageSharp.Processing.ProcessingExtensions.Mutate(sheet, x => SixLabors.ImageSharp.Processing.DrawImageExtensions.DrawImage(x, panel, at, 1f));
        }

        AtomicFile.Write(path, s => SixLabors.ImageSharp.ImageExtensions.SaveAsPng(sheet, s));
    }

    /// <summary>The camera's track over the horizon (a filled circle), square units, as PNG bytes of a panel.</summary>
    private static byte[] TrackPanel(Plot plot, double[] x, double[] y, double horizon, string yLabel, string title)
    {
        AddCurve(plot, Circle(horizon), Colors.Black, 1, "horizon", filled: true);
        Track(plot, x, y);
        plot.Axes.SquareUnits();
        plot.XLabel("x (M)");
        plot.YLabel(yLabel);
        plot.Title(title);
        plot.ShowLegend(Alignment.UpperRight);
        return plot.GetImageBytes(600, 420, ImageFormat.Png);
    }

    /// <summary>The disc seen edge-on in a plane through the spin axis: two thick segments from rin to rout.</summary>
    private static void DiscInPlane(Plot plot, double a, double rin, double rout)
    {
        foreach (double side in new[] { 1.0, -1.0 })
        {
            double x0 = side * Math.Sqrt((rin * rin) + (a * a)), x1 = side * Math.Sqrt((rout * rout) + (a * a));
            var disc = plot.Add.Line(x0, 0, x1, 0);
            disc.Color = Colors.DarkGoldenRod;
            disc.LineWidth = 4;
            disc.LegendText = side > 0 ? "disc" : string.Empty;
        }
    }

    private static byte[] TimePanel(double[] t, double[] y, string label, string title)
    {
        var plot = new Plot();
        var line = plot.Add.ScatterLine(t, y, Colors.C0);
        line.LineWidth = 2;
        plot.XLabel("time (s)");
        plot.YLabel(label);
        plot.Title(title);
        return plot.GetImageBytes(600, 420, ImageFormat.Png);
    }

    private static void Track(Plot plot, double[] x, double[] y)
    {
        var line = plot.Add.ScatterLine(x, y, Colors.C0);
        line.LineWidth = 2;
        line.LegendText = "camera";
        var start = plot.Add.Marker(x[0], y[0], MarkerShape.FilledCircle, 9, Colors.Green);
        start.LegendText = "start";
        var end = plot.Add.Marker(x[^1], y[^1], MarkerShape.FilledSquare, 9, Colors.Red);
        end.LegendText = "end";
    }

    private static (double X, double Z)[] Circle(double radius) =>
        Enumerable.Range(0, 181).Select(i => (radius * Math.Cos(i * Math.PI / 90), radius * Math.Sin(i * Math.PI / 90))).ToArray();

    private static void AddCurve(Plot plot, IReadOnlyList<(double X, double Z)> points, Color colour, float width, string? label, bool dashed = false, bool filled = false)
    {
        if (filled)
        {
            var polygon = plot.Add.Polygon(points.Select(p => new Coordinates(p.X, p.Z)).ToArray());
            polygon.FillColor = colour;
            polygon.LineColor = colour;
            polygon.LegendText = label ?? string.Empty;
            return;
        }

        var line = plot.Add.ScatterLine(points.Select(p => p.X).ToArray(), points.Select(p => p.Z).ToArray(), colour);
        line.LineWidth = width;
        line.LinePattern = dashed ? LinePattern.Dashed : LinePattern.Solid;
        line.LegendText = label ?? string.Empty;
    }

    private static void LogAxes(Plot plot, string x, string y)
    {
        foreach (IAxis axis in new IAxis[] { plot.Axes.Bottom, plot.Axes.Left })
        {
            axis.TickGenerator = new ScottPlot.TickGenerators.NumericAutomatic
            {
                MinorTickGenerator = new ScottPlot.TickGenerators.LogMinorTickGenerator(),
                IntegerTicksOnly = true,
                LabelFormatter = v => FormattableString.Invariant($"1e{v:0}"),
            };
        }

        plot.XLabel(x);
        plot.YLabel(y);
        plot.ShowLegend();
    }

    private static void Save(Plot plot, string path, int width = 800, int height = 560)
    {
        byte[] png = plot.GetImageBytes(width, height, ImageFormat.Png);
        AtomicFile.Write(path, s => s.Write(png));
    }
}
