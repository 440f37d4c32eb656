using System.Collections.Generic;
using GraviRayTrace.Cli.Reports;

namespace GraviRayTrace.Cli;

/// <summary>
/// The worker build's stand-in for <c>Charts</c> (built with <c>-p:GravirayCharts=false</c>): no chart library, so
/// each chart is a usage error (exit 2) that names the build to use. What does not draw is unchanged.
/// </summary>
internal static class Charts
{
    private const string Message = "this is graviray's worker build, without the chart library; draw charts with the full build (graviray-<version>-<platform>, not -worker)";

    /// <summary>Refuses a command that draws charts before it starts its work, not after.</summary>
    public static void EnsureAvailable() => throw new UsageException(Message);

    public static void RayErrorAgainstTime(AccuracyReport report, string path) => throw new UsageException(Message);

    public static void FrameErrorAgainstTime(AccuracyReport report, string path) => throw new UsageException(Message);

    public static void TimePerQuality(AccuracyReport report, string path) => throw new UsageException(Message);

    public static void RayFanDiagram(RayFanSettings settings, IReadOnlyList<FanRay> rays, double extent, string path) => throw new UsageException(Message);

    public static void CameraPath(IReadOnlyList<PathSample> samples, string title, string path) => throw new UsageException(Message);
}
