using System;
using System.Diagnostics;
using System.IO;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Queue;

/// <summary>Runs where this process may mount a tmpfs (root on Linux, as CI runs); elsewhere reported as skipped.</summary>
public sealed class MountFactAttribute : FactAttribute
{
    public MountFactAttribute()
    {
        if (!ReadOnlyShareTests.CanMount.Value)
        {
            Skip = "needs permission to mount a tmpfs (root on Linux; .ci/run runs as root)";
        }
    }
}

/// <summary>A film on a read-only share: the cause named at once, not a minute's wait blamed on another process.</summary>
public sealed class ReadOnlyShareTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-ro-").FullName;

    public static Lazy<bool> CanMount { get; } = new(() =>
    {
        if (!OperatingSystem.IsLinux())
        {
            return false;
        }

        string probe = Directory.CreateTempSubdirectory("graviray-mount-probe-").FullName;
        try
        {
            return Run("mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", probe) == 0 && Run("umount", probe) == 0;
        }
        catch (System.ComponentModel.Win32Exception)
        {
            return false;
        }
        finally
        {
            Directory.Delete(probe);
        }
    });

    public void Dispose()
    {
        Run("umount", _folder);
        Directory.Delete(_folder, recursive: true);
    }

    private static int Run(string tool, params string[] args)
    {
        var start = new ProcessStartInfo(tool) { RedirectStandardError = true, RedirectStandardOutput = true, UseShellExecute = false };
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        using Process process = Process.Start(start)!;
        process.WaitForExit();
        return process.ExitCode;
    }

    [MountFact]
    public void AReadOnlyShareIsNamedAtOnce()
    {
        Assert.Equal(0, Run("mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", _folder));
        string control = Path.Combine(_folder, "c.control");
        File.WriteAllText(control, "DefaultPath\nframes\n8 6\n25\nLow\n0 2 gone 2000-01-01T00:00:00.000Z\n");
        Assert.Equal(0, Run("mount", "-o", "remount,ro", _folder));

        var watch = Stopwatch.StartNew();
        CliRun reset = CliRunner.Run("control", "reset", control, "--stale");
        Assert.Equal(1, reset.ExitCode);
        Assert.Contains("Read-only file system", reset.Error);
        Assert.DoesNotContain("another process", reset.Error);
        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(20), "it waited out the lock timeout");
    }
}
