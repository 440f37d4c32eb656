using System;
using System.Diagnostics;
using System.IO;
using System.Threading;
using GraviRayTrace.IO;

namespace GraviRayTrace.Cli;

/// <summary>
/// The test hook behind GRAVIRAY_FAULT, read here in the host and nowhere in the library: NAME kills the process
/// the first time the protocol reaches step NAME, NAME:N the N-th time, and disk-full makes every file write fail
/// with the I/O error of a full disk, exit0@NAME ends the process with Environment.Exit(0) at step NAME (as a
/// plugin that calls it would), and read-error:N makes the N-th read of a frame (by video) fail as a failing
/// disk or share does. Steps: locked, read, temp-written, written, claimed, rendered, png-written,
/// finished.
/// </summary>
internal sealed class EnvironmentFaultHook : IFaultHook
{
    /// <summary>The environment variable.</summary>
    public const string Variable = "GRAVIRAY_FAULT";

    private readonly string _point;
    private readonly int _count;
    private int _seen;

    private EnvironmentFaultHook(string point, int count)
    {
        _point = point;
        _count = count;
    }

    /// <summary>The hook the environment asks for, or none.</summary>
    /// <returns>The hook.</returns>
    public static IFaultHook FromEnvironment()
    {
        string? spec = Environment.GetEnvironmentVariable(Variable);
        if (string.IsNullOrWhiteSpace(spec))
        {
            return NoFaults.Instance;
        }

        string[] parts = spec.Split(':');
        return new EnvironmentFaultHook(parts[0], parts.Length > 1 && int.TryParse(parts[1], out int n) ? n : 1);
    }

    public void Reached(string point)
    {
        if (_point == "exit0@" + point)
        {
            Environment.Exit(0);
        }

        if (_point == point && Interlocked.Increment(ref _seen) == _count)
        {
            // As abrupt as SIGKILL: no finally blocks, no flushing.
            Process.GetCurrentProcess().Kill();
        }
    }

    public void BeforeWrite(string path)
    {
        if (_point == "disk-full")
        {
            throw new IOException($"No space left on device : '{path}'");
        }
    }

    public void BeforeRead(string path)
    {
        if (_point == "read-error" && Interlocked.Increment(ref _seen) == _count)
        {
            throw new IOException($"Input/output error : '{path}'");
        }
    }
}
