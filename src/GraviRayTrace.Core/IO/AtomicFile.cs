using System;
using System.IO;
using System.Text;

namespace GraviRayTrace.IO;

/// <summary>
/// Writes a file so that a reader sees either the old file or the whole new one, never a part:
/// the content goes to a temporary file in the same folder, is flushed to disk, then renamed over
/// the target (an atomic replace on NTFS, ext4, NFS and SMB). On failure the target is untouched
/// and the temporary file is removed.
/// </summary>
public static class AtomicFile
{
    /// <summary>Writes bytes produced by <paramref name="write"/> to <paramref name="path"/> atomically.</summary>
    /// <param name="path">The target file.</param>
    /// <param name="write">Writes the content to the given stream.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    public static void Write(string path, Action<Stream> write, IFaultHook? faults = null)
    {
        ArgumentNullException.ThrowIfNull(write);
        faults ??= NoFaults.Instance;
        string full = Path.GetFullPath(path);
        string folder = Path.GetDirectoryName(full) ?? ".";
        string temp = Path.Combine(folder, "." + Path.GetFileName(full) + "." + Guid.NewGuid().ToString("N") + ".tmp");
        try
        {
            using (var stream = new FileStream(temp, FileMode.CreateNew, FileAccess.Write, FileShare.None, 1 << 16))
            {
                faults.BeforeWrite(full);
                write(stream);
                stream.Flush(flushToDisk: true);
            }

            faults.Reached("temp-written");
            File.Move(temp, full, overwrite: true);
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
    public static void WriteAllText(string path, string text, IFaultHook? faults = null)
    {
        byte[] bytes = new UTF8Encoding(false).GetBytes(text);
        Write(path, s => s.Write(bytes), faults);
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
