using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Linq;
using System.Threading;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Queue;

/// <summary>
/// Runs only where the win-x64 build and Wine are at hand: .ci/run installs Debian's wine64, publishes the build and
/// sets GRAVIRAY_WINE_BUILD to its folder (and WINEPREFIX). Elsewhere the test is reported as skipped, not passed.
/// </summary>
public sealed class WineFactAttribute : FactAttribute
{
    public WineFactAttribute()
    {
        if (WindowsUnderWineTests.Build is null)
        {
            Skip = "needs GRAVIRAY_WINE_BUILD (the win-x64 build) and wine on PATH; .ci/run sets both up";
        }
    }
}

/// <summary>
/// The frame queue under Windows' file-sharing rules, which Wine follows: replacing a file that another process has
/// open. Before File.Replace and the retries, a worker died ("Access to the path is denied") in 8 of 15 such runs.
/// </summary>
[Collection("worker processes")]
public sealed class WindowsUnderWineTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-wine-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    /// <summary>Gets the folder of the win-x64 build, or null when this machine cannot run it.</summary>
    public static string? Build
    {
        get
        {
            string? build = Environment.GetEnvironmentVariable("GRAVIRAY_WINE_BUILD");
            bool wine = (Environment.GetEnvironmentVariable("PATH") ?? string.Empty).Split(Path.PathSeparator).Any(d => File.Exists(Path.Combine(d, "wine")));
            return build is not null && wine && File.Exists(Path.Combine(build, "graviray.exe")) ? build : null;
        }
    }

    private static Process Wine(string output, params string[] args)
    {
        var start = new ProcessStartInfo("wine") { UseShellExecute = false, RedirectStandardOutput = true, RedirectStandardError = true };
        start.ArgumentList.Add(Path.Combine(Build!, "graviray.exe"));
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        start.Environment["WINEDEBUG"] = "-all";
        start.Environment["WINEDLLOVERRIDES"] = "winedbg.exe=d"; // else a crashed process exits 0 under Wine's debugger
        var process = Process.Start(start)!;
        process.OutputDataReceived += (_, e) => Append(output, e.Data);
        process.ErrorDataReceived += (_, e) => Append(output, e.Data);
        process.BeginOutputReadLine();
        process.BeginErrorReadLine();
        return process;
    }

    /// <summary>
    /// Appends a line of a Wine process's output to its log. A Wine helper may hold the pipes open and write after the
    /// test ended and removed its folder: a line then has nowhere to go, and must not crash the test host.
    /// </summary>
    private static void Append(string log, string? line)
    {
        try
        {
            File.AppendAllText(log, line + "\n");
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            // The folder is gone: the test is over.
        }
    }

    private static int Finish(Process process, TimeSpan timeout)
    {
        if (!process.WaitForExit(timeout))
        {
            process.Kill(entireProcessTree: true);
            return -1;
        }

        // Drain the output, but boundedly: a Wine helper process may inherit the pipes and hold them open.
        process.WaitForExit(TimeSpan.FromSeconds(5));
        return process.ExitCode;
    }

    /// <summary>
    /// Starts the Wine server for this test's processes first, on its own: started by the first Wine process it
    /// would inherit that process's redirected output and hold the pipes open after every process exits.
    /// </summary>
    private static void StartWineServer()
    {
        var start = new ProcessStartInfo("wineserver") { UseShellExecute = false, RedirectStandardOutput = false, RedirectStandardError = false };
        start.ArgumentList.Add("--persistent=10");
        using Process server = Process.Start(start)!;
        server.WaitForExit(TimeSpan.FromSeconds(30));
    }

    [WineFact]
    public void ThreeWorkersAndStatusLoopsUnderWindowsRulesFinishEveryFrame()
    {
        StartWineServer();
        string control = Path.Combine(_folder, "s.control");
        Assert.Equal(0, Finish(Wine(Path.Combine(_folder, "init.log"), "control", "init", control, "--width", "8", "--height", "6", "--quality", "Low", "--frames", "0-40"), TimeSpan.FromMinutes(2)));

        Process[] workers = Enumerable.Range(1, 3).Select(i => Wine(Path.Combine(_folder, $"w{i}.log"), "render", control, "--worker", $"w{i}", "--lease", "30")).ToArray();

        // Two loops of `control status`, each a Wine process that opens the control file while workers replace it.
        var statusCodes = new List<int>();
        using var done = new CancellationTokenSource();
        Thread[] loops = Enumerable.Range(0, 2).Select(k => new Thread(() =>
        {
            while (!done.IsCancellationRequested)
            {
                int code = Finish(Wine(Path.Combine(_folder, $"status{k}.log"), "control", "status", control), TimeSpan.FromMinutes(1));
                lock (statusCodes)
                {
                    statusCodes.Add(code);
                }
            }
        })).ToArray();
        foreach (Thread loop in loops)
        {
            loop.Start();
        }

        int[] codes = workers.Select(w => Finish(w, TimeSpan.FromMinutes(5))).ToArray();
        done.Cancel();
        foreach (Thread loop in loops)
        {
            loop.Join();
        }

        string logs = string.Join("\n", Directory.GetFiles(_folder, "*.log").Select(f => Path.GetFileName(f) + ":\n" + File.ReadAllText(f)));
        Assert.True(codes.All(c => c == 0), $"worker exit codes {string.Join(", ", codes)}\n{logs}");
        Assert.True(statusCodes.Count > 0 && statusCodes.All(c => c == 0), $"status exit codes {string.Join(", ", statusCodes)}\n{logs}");
        ControlFile file = ControlFile.Parse(File.ReadAllText(control), control);
        Assert.Equal(41, file.Frames.Count);
        Assert.All(file.Frames.Values, e => Assert.Equal(FrameStatus.Finished, e.Status));
        Assert.All(file.Frames.Keys, f => Assert.True(File.Exists(GraviRayTrace.Jobs.RenderJob.FramePath(Path.Combine(_folder, "frames"), f))));
    }
}
