using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Net;
using System.Net.Sockets;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Queue;

/// <summary>
/// Runs where Debian's slurm-wlm and munge are installed and this process is root (.ci/run installs both and runs as
/// root); elsewhere reported as skipped.
/// </summary>
public sealed class SlurmFactAttribute : FactAttribute
{
    public SlurmFactAttribute()
    {
        string[] tools = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo"];
        if (!OperatingSystem.IsLinux() || Environment.UserName != "root" || tools.Any(t => !Commands.FfmpegFactAttribute.OnPath(t) && !File.Exists("/usr/sbin/" + t)))
        {
            Skip = "needs root and Debian's slurm-wlm and munge (apt-get install slurm-wlm munge); .ci/run installs them";
        }
    }
}

/// <summary>
/// The README's scheduler recipes on a real single-node Slurm, started for the test from a configuration in a
/// temporary folder (munged, slurmctld and slurmd as child processes, stopped at the end): an indexed array over a
/// film whose frames do not start at 0, and long-lived workers sharing one film.
/// </summary>
[Collection("worker processes")]
public sealed class SlurmTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-slurm-").FullName;
    private readonly List<Process> _daemons = [];
    private readonly Dictionary<string, string> _environment = [];

    public void Dispose()
    {
        Run("scancel", "--full", "--user", "root");
        foreach (Process daemon in Enumerable.Reverse(_daemons))
        {
            try
            {
                daemon.Kill(entireProcessTree: true);
                daemon.WaitForExit(10_000);
            }
            catch (InvalidOperationException)
            {
                // Gone already.
            }

            daemon.Dispose();
        }

        Directory.Delete(_folder, recursive: true);
    }

    private static string Tool(string name) => File.Exists("/usr/sbin/" + name) ? "/usr/sbin/" + name : name;

    private static int FreePort()
    {
        using var listener = new TcpListener(IPAddress.Loopback, 0);
        listener.Start();
        return ((IPEndPoint)listener.LocalEndpoint).Port;
    }

    private (int Code, string Output) Run(string tool, params string[] args)
    {
        var start = new ProcessStartInfo(Tool(tool)) { RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false };
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        foreach ((string key, string value) in _environment)
        {
            start.Environment[key] = value;
        }

        using Process process = Process.Start(start)!;
        string output = process.StandardOutput.ReadToEnd() + process.StandardError.ReadToEnd();
        process.WaitForExit();
        return (process.ExitCode, output);
    }

    private void Daemon(string tool, params string[] args)
    {
        var start = new ProcessStartInfo(Tool(tool)) { RedirectStandardOutput = true, RedirectStandardError = true, UseShellExecute = false };
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        foreach ((string key, string value) in _environment)
        {
            start.Environment[key] = value;
        }

        Process process = Process.Start(start)!;
        process.OutputDataReceived += (_, _) => { };
        process.ErrorDataReceived += (_, _) => { };
        process.BeginOutputReadLine();
        process.BeginErrorReadLine();
        _daemons.Add(process);
    }

    private void StartCluster()
    {
        if (!OperatingSystem.IsLinux())
        {
            throw new PlatformNotSupportedException("Slurm runs on Linux");
        }

        string munge = Path.Combine(_folder, "munge");
        Directory.CreateDirectory(munge);
        File.SetUnixFileMode(munge, UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.UserExecute);
        string key = Path.Combine(munge, "munge.key");
        File.WriteAllBytes(key, System.Security.Cryptography.RandomNumberGenerator.GetBytes(1024));
        File.SetUnixFileMode(key, UnixFileMode.UserRead | UnixFileMode.UserWrite);
        string socket = Path.Combine(munge, "munge.socket");
        foreach (string dir in new[] { "state", "spool", "log", "run" })
        {
            Directory.CreateDirectory(Path.Combine(_folder, dir));
        }

        string host = Run("hostname", "-s").Output.Trim();
        string conf = Path.Combine(_folder, "slurm.conf");
        File.WriteAllText(conf, string.Join('\n',
        [
            "ClusterName=graviray-test",
            $"SlurmctldHost={host}",
            "SlurmUser=root",
            "SlurmdUser=root",
            "AuthType=auth/munge",
            $"AuthInfo=socket={socket}",
            "CredType=cred/munge",
            $"StateSaveLocation={_folder}/state",
            $"SlurmdSpoolDir={_folder}/spool",
            $"SlurmctldPidFile={_folder}/run/slurmctld.pid",
            $"SlurmdPidFile={_folder}/run/slurmd.pid",
            string.Create(CultureInfo.InvariantCulture, $"SlurmctldPort={FreePort()}"),
            string.Create(CultureInfo.InvariantCulture, $"SlurmdPort={FreePort()}"),
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            "SchedulerType=sched/builtin",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core",
            "ReturnToService=2",
            "MpiDefault=none",
            $"SlurmctldLogFile={_folder}/log/slurmctld.log",
            $"SlurmdLogFile={_folder}/log/slurmd.log",
            string.Create(CultureInfo.InvariantCulture, $"NodeName={host} CPUs={Environment.ProcessorCount} State=UNKNOWN"),
            $"PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES",
            string.Empty,
        ]));
        _environment["SLURM_CONF"] = conf;
        Daemon("munged", "--foreground", "--force", $"--key-file={key}", $"--socket={socket}", $"--pid-file={_folder}/run/munged.pid", $"--log-file={_folder}/log/munged.log", $"--seed-file={munge}/seed");
        Worker.WaitUntil(() => File.Exists(socket), TimeSpan.FromSeconds(30), "munged's socket");
        Daemon("slurmctld", "-D", "-i", "-f", conf);
        Daemon("slurmd", "-D", "-f", conf);
        Worker.WaitUntil(() => Run("sinfo", "-h", "-o", "%t").Output.Trim() is "idle" or "mix" or "alloc", TimeSpan.FromSeconds(60), "an idle Slurm node: " + SafeTail(Path.Combine(_folder, "log", "slurmctld.log")));
    }

    private static string SafeTail(string path) => File.Exists(path) ? string.Join(" | ", File.ReadLines(path).TakeLast(5)) : "(no log)";

    private string Film(string name, string frames)
    {
        string control = Path.Combine(_folder, name + ".control");
        CliRun init = CliRunner.Run("control", "init", control, "--output", "frames-" + name, "--width", "16", "--height", "12", "--quality", "Low", "--frames", frames);
        Assert.True(init.ExitCode == 0, init.Error);
        return control;
    }

    private static string Graviray => $"dotnet {Path.Combine(AppContext.BaseDirectory, "graviray.dll")}";

    private void AssertEveryFrameFinishedOnceWithItsPng(string control)
    {
        ControlFile file = ControlFile.Parse(File.ReadAllText(control), control);
        Assert.All(file.Frames, f => Assert.Equal(FrameStatus.Finished, f.Value.Status));
        foreach (int frame in file.Frames.Keys)
        {
            Assert.Null(PngCheck.Problem(Jobs.RenderJob.FramePath(Path.Combine(_folder, "frames-" + Path.GetFileNameWithoutExtension(control)), frame), 16, 12));
        }
    }

    [SlurmFact]
    public void TheReadmesRecipesRenderEveryFrameOnARealSlurm()
    {
        StartCluster();

        // One task a frame, over a film numbered 4400-4450:10: task k renders the k-th frame the file lists.
        string indexed = Film("indexed", "4400-4450:10");
        (int code, string output) = Run("sbatch", "--array=0-5", "-o", Path.Combine(_folder, "log", "indexed-%a.out"),
            "--wrap", $"{Graviray} render {indexed} --frame-index-env SLURM_ARRAY_TASK_ID --threads 1");
        Assert.True(code == 0, output);

        // Long-lived workers, two array tasks sharing one film until it is done.
        string shared = Film("shared", "0-11");
        (code, output) = Run("sbatch", "--array=0-1", "-o", Path.Combine(_folder, "log", "shared-%a.out"), "--wrap", $"{Graviray} render {shared} --threads 1");
        Assert.True(code == 0, output);

        Worker.WaitUntil(() => Run("squeue", "-h").Output.Trim().Length == 0, TimeSpan.FromMinutes(4),
            "the jobs to end: " + string.Join(" | ", Directory.GetFiles(Path.Combine(_folder, "log"), "*.out").Select(SafeTail)));
        AssertEveryFrameFinishedOnceWithItsPng(indexed);
        AssertEveryFrameFinishedOnceWithItsPng(shared);

        // Each frame was rendered once: a "done" line per frame over all the tasks' logs.
        string logs = string.Concat(Directory.GetFiles(Path.Combine(_folder, "log"), "*.out").Select(File.ReadAllText));
        Assert.Equal(6 + 12, System.Text.RegularExpressions.Regex.Count(logs, @"frame \d+: done"));
    }
}
