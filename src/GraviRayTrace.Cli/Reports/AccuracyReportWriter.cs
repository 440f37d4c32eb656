using System;
using System.Globalization;
using System.Linq;
using System.Text;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Reports;

/// <summary>The accuracy report as Markdown and CSV.</summary>
public static class AccuracyReportWriter
{
    /// <summary>Markdown tables: rays, frames, effects.</summary>
    /// <param name="report">The report.</param>
    /// <returns>The text.</returns>
    public static string ToMarkdown(AccuracyReport report)
    {
        ArgumentNullException.ThrowIfNull(report);
        var text = new StringBuilder();
        text.Append(CultureInfo.InvariantCulture, $"Rays, each judged against its own solution at tolerance {report.RayReferenceTolerance:0e0} (median of {report.Runs} timed runs):\n\n");
        text.Append("| rays | tolerance | us per ray | steps | RHS | direction error median / max (rad) | disc r error median / max | outcome or crossings changed |\n");
        text.Append("|---|---|---|---|---|---|---|---|\n");
        foreach (RayRow r in report.Rays)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {r.RayClass} ({r.Rays}) | {r.Tolerance:0e0} | {r.SecondsPerRay * 1e6:F1} | {r.StepsPerRay:F0} | {r.RhsPerRay:F0} | {E(r.DirectionMedian)} / {E(r.DirectionMax)} | {E(r.RadiusMedian)} / {E(r.RadiusMax)} | {r.OutcomesChanged} |\n");
        }

        RayRow[] wide = report.Rays.Where(r => r.RayClass == "wide").ToArray();
        if (wide.Length > 0)
        {
            text.Append("\nWide rays: the largest direction error over the tolerance times the ray's impact parameter b, per tolerance: ");
            text.AppendJoin(", ", wide.Select(r => string.Create(CultureInfo.InvariantCulture, $"{r.DirectionMaxPerImpact / r.Tolerance:F3} at {r.Tolerance:0e0}")));
            text.Append(" (`PictureTolerance.ImpactAmplification` bounds it).\n");
        }

        (int w, int h) = report.ImageSize;
        text.Append(CultureInfo.InvariantCulture, $"\nFrames of the default scene at {w} x {h}, against {report.ImageReference.Quality} at tolerance {report.ImageReference.Tolerance:0e0}:\n\n");
        text.Append("| quality | tolerance | seconds | rays per pixel | pixels whose outcome changes | colour difference mean / max (of 1) |\n");
        text.Append("|---|---|---|---|---|---|\n");
        foreach (ImageRow r in report.Images)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {r.Quality} | {r.Tolerance:0e0} | {r.Seconds:F3} | {r.RaysPerPixel:F2} | {r.OutcomeChangedFraction:P2} | {r.MeanColourDifference:F4} / {r.MaxColourDifference:F3} |\n");
        }

        text.Append(CultureInfo.InvariantCulture, $"\nEach effect alone (High, {w} x {h}):\n\n| effects | seconds | rays |\n|---|---|---|\n");
        foreach (EffectRow r in report.Effects)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {EffectNames.Format(r.Effects)} | {r.Seconds:F3} | {r.Rays} |\n");
        }

        (int pw, int ph) = report.PathSize;
        text.Append(CultureInfo.InvariantCulture, $"\nFrames of the 2015 path (DefaultPath, 25 fps) at {pw} x {ph} High, at the tolerance the picture chose, against the same frame at 1e-12; time against the old fixed 1e-9:\n\n");
        text.Append("| frame | r | picture tolerance | pixels that differ (at 1e-9) | largest difference of 255 (at 1e-9) | seconds | at 1e-9 | time saved |\n|---|---|---|---|---|---|---|---|\n");
        foreach (PathFrameRow r in report.PathFrames)
        {
            text.Append(CultureInfo.InvariantCulture, $"| {r.Frame} | {r.Distance:0.#} | {r.Tolerance:0.0e0} | {r.PixelsDiffering} of {r.Pixels} ({r.DefaultPixelsDiffering}) | {r.MaxDifference} ({r.DefaultMaxDifference}) | {r.Seconds:F2} | {r.DefaultSeconds:F2} | {1 - (r.Seconds / r.DefaultSeconds):P0} |\n");
        }

        return text.ToString();
    }

    /// <summary>One CSV of every row, with a kind column.</summary>
    /// <param name="report">The report.</param>
    /// <returns>The text.</returns>
    public static string ToCsv(AccuracyReport report)
    {
        ArgumentNullException.ThrowIfNull(report);
        var text = new StringBuilder("kind,name,tolerance,reference_tolerance,seconds,steps_per_ray,rhs_per_ray,rays_per_pixel,error_median,error_max,radius_error_median,radius_error_max,changed,error_max_per_b\n");
        foreach (RayRow r in report.Rays)
        {
            text.Append(CultureInfo.InvariantCulture, $"ray,{r.RayClass},{r.Tolerance:R},{report.RayReferenceTolerance:R},{r.SecondsPerRay:R},{r.StepsPerRay:R},{r.RhsPerRay:R},,{r.DirectionMedian:R},{r.DirectionMax:R},{r.RadiusMedian:R},{r.RadiusMax:R},{r.OutcomesChanged},{r.DirectionMaxPerImpact:R}\n");
        }

        foreach (ImageRow r in report.Images)
        {
            text.Append(CultureInfo.InvariantCulture, $"frame,{r.Quality},{r.Tolerance:R},{report.ImageReference.Tolerance:R},{r.Seconds:R},,,{r.RaysPerPixel:R},{r.MeanColourDifference:R},{r.MaxColourDifference:R},,,{r.OutcomeChangedFraction:R}\n");
        }

        foreach (EffectRow r in report.Effects)
        {
            text.Append(CultureInfo.InvariantCulture, $"effect,{EffectNames.Format(r.Effects).Replace(',', '+')},,,{r.Seconds:R},,,,,,,,\n");
        }

        foreach (PathFrameRow r in report.PathFrames)
        {
            text.Append(CultureInfo.InvariantCulture, $"path,{r.Frame},{r.Tolerance:R},1e-12,{r.Seconds:R},,,,,{r.MaxDifference},,,{r.PixelsDiffering}\n");
            text.Append(CultureInfo.InvariantCulture, $"path,{r.Frame},{TraceSettings.DefaultTolerance:R},1e-12,{r.DefaultSeconds:R},,,,,{r.DefaultMaxDifference},,,{r.DefaultPixelsDiffering}\n");
        }

        return text.ToString();
    }

    private static string E(double value) => double.IsNaN(value) ? "-" : value.ToString("0.0e0", CultureInfo.InvariantCulture);
}
