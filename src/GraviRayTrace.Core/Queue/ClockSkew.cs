using System;
using System.IO;

namespace GraviRayTrace.Queue;

/// <summary>
/// How far this machine's clock is from the file server's. Leases are written and compared by each worker's own
/// clock, so a worker whose clock runs ahead takes over live claims early, and one that runs behind keeps a dead
/// worker's frame waiting too long. The server stamps a file's modification time when it is written, which gives
/// its clock: a probe file is written between two readings of ours.
/// </summary>
public static class ClockSkew
{
    /// <summary>The skew above which a worker warns: a few seconds, well above file-time resolution (2 s on FAT and some SMB servers).</summary>
    public static readonly TimeSpan WarnAbove = TimeSpan.FromSeconds(5);

    /// <summary>Measures the skew in a folder of the share.</summary>
    /// <param name="folder">A folder on the share (the control file's).</param>
    /// <param name="clock">This machine's clock (a test passes one that is off).</param>
    /// <returns>The server's time minus ours (0 when the server's stamp lies between our two readings), or null when no probe could be written.</returns>
    public static TimeSpan? Measure(string folder, Func<DateTimeOffset>? clock = null)
    {
        clock ??= () => DateTimeOffset.UtcNow;
        string probe = IO.AtomicFile.ProbeName(folder, "graviray-clock");
        try
        {
            DateTimeOffset before = clock();
            File.WriteAllBytes(probe, [1]);
            DateTimeOffset after = clock();
            var server = new DateTimeOffset(File.GetLastWriteTimeUtc(probe), TimeSpan.Zero);
            return server < before ? server - before : server > after ? server - after : TimeSpan.Zero;
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return null;
        }
        finally
        {
            try
            {
                File.Delete(probe);
            }
            catch (Exception e) when (e is IOException or UnauthorizedAccessException)
            {
                // A stray probe is harmless; stale *.tmp files are not ours to read.
            }
        }
    }

    /// <summary>The warning for a skew, or null when it is small.</summary>
    /// <param name="skew">The server's time minus ours.</param>
    /// <returns>The message, or null.</returns>
    public static string? Warning(TimeSpan? skew) => skew is TimeSpan s && s.Duration() > WarnAbove
        ? FormattableString.Invariant(
            $"this machine's clock is {s.Duration().TotalSeconds:F0} s {(s > TimeSpan.Zero ? "behind" : "ahead of")} the file server's; leases are compared by each machine's own clock, so set the clock (NTP) or claims may be taken over early or wait too long")
        : null;
}
