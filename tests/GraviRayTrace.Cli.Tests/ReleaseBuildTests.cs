using System;
using System.Diagnostics;
using System.IO;
using System.Linq;
using Xunit;

namespace GraviRayTrace.Cli.Tests;

/// <summary>
/// Runs only where a release of this machine's RID was built: .ci/run runs .ci/release for it and sets
/// GRAVIRAY_RELEASE_DIR to its folder. Elsewhere the test is reported as skipped.
/// </summary>
public sealed class ReleaseFactAttribute : FactAttribute
{
    public ReleaseFactAttribute()
    {
        if (ReleaseBuildTests.Folder is null)
        {
            Skip = "needs GRAVIRAY_RELEASE_DIR, a folder .ci/release wrote for this machine (RIDS=linux-x64 OUT=DIR .ci/release); .ci/run makes one";
        }
    }
}

/// <summary>The packages a farm installs: the worker build renders, has no chart library, and both carry their notices.</summary>
public sealed class ReleaseBuildTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-release-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    public static string? Folder => Environment.GetEnvironmentVariable("GRAVIRAY_RELEASE_DIR") is string d && Directory.Exists(d) ? d : null;

    private static string Build(string suffix) =>
        Directory.GetDirectories(Folder!, "graviray-*").Single(d => d.EndsWith(suffix, StringComparison.Ordinal) && (suffix.Length > 0 || !d.EndsWith("-worker", StringComparison.Ordinal)));

    private static (int Code, string Output) Run(string build, params string[] args)
    {
        var start = new ProcessStartInfo(Path.Combine(build, OperatingSystem.IsWindows() ? "graviray.exe" : "graviray")) { RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false };
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        using Process process = Process.Start(start)!;
        System.Threading.Tasks.Task<string> error = process.StandardError.ReadToEndAsync();
        string output = process.StandardOutput.ReadToEnd();
        Assert.True(process.WaitForExit(TimeSpan.FromMinutes(2)), "the release build hung");
        return (process.ExitCode, output + error.Result);
    }

    [ReleaseFact]
    public void TheWorkerBuildRendersAndHasNoChartLibrary()
    {
        string worker = Build("-worker");
        string[] files = Directory.GetFiles(worker, "*", SearchOption.AllDirectories).Select(Path.GetFileName).ToArray()!;
        Assert.DoesNotContain(files, f => f.Contains("Skia", StringComparison.OrdinalIgnoreCase) || f.Contains("HarfBuzz", StringComparison.OrdinalIgnoreCase) || f.Contains("ScottPlot", StringComparison.OrdinalIgnoreCase));
        Assert.Contains("THIRD-PARTY-NOTICES.md", files);
        Assert.Contains("Apache-2.0.txt", files);
        Assert.Contains("LICENSE-d3-celestial.txt", files);

        string control = Path.Combine(_folder, "c.control");
        Assert.Equal(0, Run(worker, "control", "init", control, "--width", "16", "--height", "12", "--quality", "Low", "--frames", "0,57").Code);
        (int code, string output) = Run(worker, "render", control);
        Assert.True(code == 0, output);
        Assert.True(File.Exists(Path.Combine(_folder, "frames", "frame00057.png")), output);

        // A chart command says so before it does any work.
        string bench = Path.Combine(_folder, "bench");
        (int benchCode, string benchOutput) = Run(worker, "bench", "accuracy", "--quick", "-o", bench);
        Assert.Equal(2, benchCode);
        Assert.Contains("worker build", benchOutput);
        Assert.False(Directory.Exists(bench));
    }

    [ReleaseFact]
    public void TheFullBuildDrawsCharts()
    {
        string full = Build(string.Empty);
        Assert.Contains(Directory.GetFiles(full).Select(Path.GetFileName), f => f!.Contains("Skia", StringComparison.OrdinalIgnoreCase));
        string chart = Path.Combine(_folder, "rays.png");
        (int code, string output) = Run(full, "plot-rays", "--rays", "5", "-o", chart);
        Assert.True(code == 0, output);
        Assert.True(new FileInfo(chart).Length > 1000);
        Assert.True(File.Exists(Path.Combine(Folder!, "SHA256SUMS")));
    }
}
