using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Text;

namespace GraviRayTrace.IO;

/// <summary>
/// Writes a file so that a reader sees either the old file or the whole new one, never a part:
/// the content goes to a temporary file in the same folder, is flushed to disk, then renamed over
/// the target (an atomic replace on NTFS, ext4, NFS and SMB). On failure the target is untouched
/// and the temporary file is removed.
/// </summary>
/// <remarks>
/// A temporary file is named <c>.{target}.{host}~{pid}.{guid}.tmp</c>, so that a worker killed mid-write leaves a
/// file that says whose it was: <see cref="RemoveStale"/> removes it at once when it was this host's and that
/// process is gone, and otherwise only after <see cref="StaleAge"/>, far longer than any write takes.
/// </remarks>
public static class AtomicFile
{
    /// <summary>The age after which another host's temporary file is taken as abandoned.</summary>
    public static readonly TimeSpan StaleAge = TimeSpan.FromHours(6);

    private const string Suffix = ".tmp";

    /// <summary>
    /// host~instance~pid: the instance tells apart processes that share a host name but not a process table (containers
    /// with host networking, PCs cloned from one image), so that a pid is only judged dead where it would be alive.
    /// </summary>
    private static readonly string s_holder = string.Concat(
        Environment.MachineName.Select(c => char.IsAsciiLetterOrDigit(c) || c is '-' or '_' ? c : '_')) + "~" + Instance() + "~" + Environment.ProcessId.ToString(System.Globalization.CultureInfo.InvariantCulture);

    /// <summary>Gets this process's holder name without its pid: host~instance.</summary>
    internal static string HostAndInstance => s_holder[..s_holder.LastIndexOf('~')];

    /// <summary>
    /// A name for a probe file (a clock or write test) in <paramref name="folder"/>, named as temporary files are, so
    /// that one a killed process leaves behind is removed by <see cref="RemoveStale"/> like any other.
    /// </summary>
    /// <param name="folder">The folder.</param>
    /// <param name="what">What the probe is for (letters and '-').</param>
    /// <returns>The path.</returns>
    public static string ProbeName(string folder, string what) =>
        Path.Combine(folder, "." + what + "." + s_holder + "." + Guid.NewGuid().ToString("N") + Suffix);

    /// <summary>This process table's identity: on Linux the boot and the PID namespace (8 hex digits of SHA-256).</summary>
    private static string Instance()
    {
        string identity;
        try
        {
            identity = OperatingSystem.IsLinux()
                ? File.ReadAllText("/proc/sys/kernel/random/boot_id").Trim() + " " + (new FileInfo("/proc/self/ns/pid").LinkTarget ?? string.Empty)
                : "one process table a host"; // Windows and macOS give a host name to one machine and one table
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            identity = "unknown";
        }

        return Convert.ToHexStringLower(System.Security.Cryptography.SHA256.HashData(Encoding.UTF8.GetBytes(identity)).AsSpan(0, 4));
    }

    /// <summary>
    /// Removes the abandoned temporary files of killed writers in a folder: this host's whose process is gone, and
    /// anyone's older than <see cref="StaleAge"/>. A live writer's file is never touched: its process is alive, and
    /// it is renamed or removed within one write.
    /// </summary>
    /// <param name="folder">The folder.</param>
    /// <returns>The files removed.</returns>
    public static IReadOnlyList<string> RemoveStale(string folder)
    {
        var removed = new List<string>();
        if (!Directory.Exists(folder))
        {
            return removed;
        }

        string host = s_holder[..s_holder.LastIndexOf('~')];
        foreach (string file in Directory.EnumerateFiles(folder, ".*" + Suffix))
        {
            // .{target}.{host}~{pid}.{32 hex}.tmp
            string[] parts = Path.GetFileName(file)[..^Suffix.Length].Split('.');
            if (parts.Length < 4 || parts[^1].Length != 32 || !parts[^1].All(char.IsAsciiHexDigit) || parts[^2].LastIndexOf('~') is not (> 0 and int tilde))
            {
                continue; // not one of ours
            }

            string owner = parts[^2][..tilde];
            bool deadHere = owner == host && int.TryParse(parts[^2][(tilde + 1)..], out int pid) && !IsAlive(pid);
            try
            {
                if (deadHere || DateTime.UtcNow - File.GetLastWriteTimeUtc(file) > StaleAge)
                {
                    File.Delete(file);
                    removed.Add(file);
                }
            }
            catch (Exception e) when (e is IOException or UnauthorizedAccessException)
            {
                // Another worker removed it first, or it is not ours to remove: either way, leave it.
            }
        }

        return removed;
    }

    /// <summary>Writes bytes produced by <paramref name="write"/> to <paramref name="path"/> atomically.</summary>
    /// <param name="path">The target file.</param>
    /// <param name="write">Writes the content to the given stream.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    /// <exception cref="FileProblemException">Something other than a regular file is at the path (a folder, a symbolic
    /// link, a FIFO, a device): it is never replaced.</exception>
    /// <param name="commit">Runs the final rename, or refuses it (returns false): the temporary file is then removed
    /// and <see cref="CommitRefusedException"/> thrown. Null: the rename just runs.</param>
    public static void Write(string path, Action<Stream> write, IFaultHook? faults = null, Func<Action, bool>? commit = null)
    {
        ArgumentNullException.ThrowIfNull(write);
        faults ??= NoFaults.Instance;
        WriteVia(
            path,
            temp =>
            {
                using var stream = new FileStream(temp, FileMode.CreateNew, FileAccess.Write, FileShare.None, 1 << 16);
                faults.BeforeWrite(Path.GetFullPath(path));
                write(stream);
                stream.Flush(flushToDisk: true);
            },
            faults,
            commit);
    }

    /// <summary>
    /// Writes a file atomically through a tool that writes by path (ffmpeg, say): <paramref name="writeTemp"/> gets
    /// the temporary file's path (named as every temporary file is, so the tool must be told the format), and the
    /// file is renamed over the target once it returns. On failure the target is untouched and the temporary file
    /// is removed.
    /// </summary>
    /// <param name="path">The target file.</param>
    /// <param name="writeTemp">Writes the temporary file, flushed to disk, before it returns.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    /// <exception cref="FileProblemException">Something other than a regular file is at the path.</exception>
    /// <param name="commit">Runs the final rename, or refuses it (see <see cref="Write"/>).</param>
    public static void WriteVia(string path, Action<string> writeTemp, IFaultHook? faults = null, Func<Action, bool>? commit = null)
    {
        ArgumentNullException.ThrowIfNull(writeTemp);
        faults ??= NoFaults.Instance;
        string full = Path.GetFullPath(path);
        if (FileKinds.OutputProblem(full) is string problem)
        {
            throw new FileProblemException(full, problem);
        }

        string folder = Path.GetDirectoryName(full) ?? ".";
        string temp = Path.Combine(folder, "." + Path.GetFileName(full) + "." + s_holder + "." + Guid.NewGuid().ToString("N") + Suffix);
        try
        {
            writeTemp(temp);
            faults.Reached("temp-written");
            KeepMode(full, temp);
            if (commit is null)
            {
                Replace(temp, full);
            }
            else if (!commit(() => Replace(temp, full)))
            {
                throw new CommitRefusedException($"{full} was left as it is: the write was not committed");
            }
        }
        catch
        {
            TryDelete(temp);
            throw;
        }
    }

    /// <summary>Writes UTF-8 text (no byte-order mark) atomically.</summary>
    /// <param name="path">The target file.</param>
    /// <param name="text">The content.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    /// <param name="commit">Runs the final rename, or refuses it (see <see cref="Write"/>).</param>
    public static void WriteAllText(string path, string text, IFaultHook? faults = null, Func<Action, bool>? commit = null) =>
        WriteBytes(path, new UTF8Encoding(false).GetBytes(text), faults, commit);

    /// <summary>Writes bytes atomically.</summary>
    /// <param name="path">The target file.</param>
    /// <param name="bytes">The content.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    /// <param name="commit">Runs the final rename, or refuses it (see <see cref="Write"/>).</param>
    public static void WriteBytes(string path, byte[] bytes, IFaultHook? faults = null, Func<Action, bool>? commit = null)
    {
        ArgumentNullException.ThrowIfNull(bytes);
        Write(path, s => s.Write(bytes), faults, commit);
    }

    /// <summary>
    /// Renames the temporary file over the target. On Windows a rename over a file another process has open is
    /// refused whatever share mode that process used (File.Move, "Access is denied"), while File.Replace succeeds
    /// when the reader shares delete, as every reader of ours does; and an antivirus or backup scanner may hold
    /// the target for a moment, so the replace is retried for up to ten seconds with backoff.
    /// </summary>
    private static void Replace(string temp, string target)
    {
        if (!OperatingSystem.IsWindows())
        {
            File.Move(temp, target, overwrite: true);
            return;
        }

        TimeSpan delay = TimeSpan.FromMilliseconds(10);
        var watch = System.Diagnostics.Stopwatch.StartNew();
        while (true)
        {
            try
            {
                if (File.Exists(target))
                {
                    File.Replace(temp, target, destinationBackupFileName: null, ignoreMetadataErrors: true);
                }
                else
                {
                    File.Move(temp, target);
                }

                return;
            }
            catch (Exception e) when ((e is UnauthorizedAccessException or IOException) && watch.Elapsed < TimeSpan.FromSeconds(10))
            {
                System.Threading.Thread.Sleep(delay);
                delay = TimeSpan.FromMilliseconds(Math.Min(delay.TotalMilliseconds * 2, 500));
            }
        }
    }

    /// <summary>
    /// Gives the new file the replaced file's permissions, so that a worker with umask 077 does not leave a shared
    /// control file only it can write, and its owner and group as far as the writer may (root: both; another user:
    /// a group it is in; else the file becomes the writer's, which the kept mode makes harmless).
    /// </summary>
    private static void KeepMode(string target, string temp)
    {
        if (OperatingSystem.IsWindows() || !File.Exists(target))
        {
            return;
        }

        try
        {
            if (FileKinds.Owner(target) is { } owner && FileKinds.Owner(temp) != owner)
            {
                FileKinds.TrySetOwner(temp, owner);
            }

            // After the owner: chown(2) clears set-user and set-group bits.
            File.SetUnixFileMode(temp, File.GetUnixFileMode(target));
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            // The replace itself decides: a file we may not read the mode of we may well not replace either.
        }
    }

    private static bool IsAlive(int pid)
    {
        try
        {
            using var process = System.Diagnostics.Process.GetProcessById(pid);
            return !process.HasExited;
        }
        catch (ArgumentException)
        {
            return false; // no such process
        }
        catch (InvalidOperationException)
        {
            return false;
        }
    }

    private static void TryDelete(string path)
    {
        try
        {
            File.Delete(path);
        }
        catch (IOException)
        {
            // Best effort: a stray temporary file is harmless and named so that nothing reads it.
        }
        catch (UnauthorizedAccessException)
        {
        }
    }
}

/// <summary>An atomic write whose final rename its caller refused: the target was left as it was.</summary>
public sealed class CommitRefusedException : IOException
{
    /// <summary>Creates the exception.</summary>
    public CommitRefusedException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public CommitRefusedException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public CommitRefusedException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}
