using System;
using System.Diagnostics;
using System.IO;

namespace GraviRayTrace.IO;

/// <summary>
/// A test hook that kills the process, or fails a write as a full disk would, at a named step of the claim and
/// update protocol: set GRAVIRAY_FAULT=NAME (kill at the first time the step is reached), NAME:N (at the N-th time),
/// or disk-full (every file write fails with an I/O error). Steps: locked, read, temp-written, written, claimed,
/// rendered, png-written, finished. Unset, it costs one static field read.
/// </summary>
public static class FaultInjection
{
    private static readonly string? s_point;
    private static readonly int s_count;
    private static int s_seen;

    static FaultInjection()
    {
        string? spec = Environment.GetEnvironmentVariable("GRAVIRAY_FAULT");
        if (string.IsNullOrWhiteSpace(spec))
        {
            return;
        }

        string[] parts = spec.Split(':');
        s_point = parts[0];
        s_count = parts.Length > 1 && int.TryParse(parts[1], out int n) ? n : 1;
    }

    /// <summary>Gets a value indicating whether writes should fail as on a full disk.</summary>
    public static bool DiskFull => s_point == "disk-full";

    /// <summary>Reached a step: dies here if asked to.</summary>
    /// <param name="name">The step.</param>
    public static void Point(string name)
    {
        if (s_point is null || s_point != name)
        {
            return;
        }

        if (System.Threading.Interlocked.Increment(ref s_seen) == s_count)
        {
            // As abrupt as SIGKILL: no finally blocks, no flushing.
            Process.GetCurrentProcess().Kill();
        }
    }

    /// <summary>Throws the error a full disk gives, when asked to.</summary>
    /// <param name="path">The file being written.</param>
    public static void ThrowIfDiskFull(string path)
    {
        if (DiskFull)
        {
            throw new IOException($"No space left on device : '{path}'");
        }
    }
}
