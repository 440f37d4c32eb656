using System;
using System.Globalization;
using System.IO;
using System.Text;

namespace GraviRayTrace.Queue;

/// <summary>
/// A lock that needs no flock, for shares where flock does not exclude (NFS mounted <c>nolock</c>, some FUSE and SMB
/// mounts, or .NET's DOTNET_SYSTEM_IO_DISABLEFILELOCKING): the file <c>CONTROL.lock.owner</c>, created with
/// O_CREAT | O_EXCL (FileMode.CreateNew, atomic on local file systems, NFSv3 and later, and SMB), holding its holder
/// and an expiry. Held only while the control file is read, changed and replaced, which takes milliseconds.
/// </summary>
/// <remarks>
/// A holder that died leaves the file behind. Once its expiry has passed (<see cref="Hold"/> after it was taken, by
/// the taker's clock) another worker moves it aside under a unique name, checks that what it moved is the very file it
/// judged stale, deletes it and tries again; had a new holder taken the lock between the check and the move, the file
/// is moved back. A file still empty (its holder between create and write) counts as fresh until its modification
/// time is <see cref="Hold"/> old. The release deletes the file only if it still holds this holder's token.
/// </remarks>
public sealed class OwnerFileLock : IDisposable
{
    /// <summary>How long a taken lock counts as held before others may take it over: far longer than any update.</summary>
    public static readonly TimeSpan Hold = TimeSpan.FromSeconds(30);

    private readonly string _path;
    private readonly string _token;
    private bool _released;

    private OwnerFileLock(string path, string token)
    {
        _path = path;
        _token = token;
    }

    /// <summary>Takes the lock if it is free (or its holder's expiry passed); never waits.</summary>
    /// <param name="path">The owner file.</param>
    /// <param name="holder">Who takes it (for a person reading the file).</param>
    /// <returns>The lock, or null when another holds it.</returns>
    public static OwnerFileLock? TryTake(string path, string holder)
    {
        ArgumentNullException.ThrowIfNull(path);
        DateTimeOffset expiry = DateTimeOffset.UtcNow + Hold;
        string token = string.Create(CultureInfo.InvariantCulture, $"{holder} {expiry.UtcDateTime:yyyy-MM-dd'T'HH:mm:ss.fff'Z'} {Guid.NewGuid():N}");
        FileStream stream;
        try
        {
            stream = new FileStream(path, FileMode.CreateNew, FileAccess.Write, FileShare.Read | FileShare.Delete);
        }
        catch (IOException)
        {
            // Held (or released between the create and this check, or a passing I/O fault): the caller tries again.
            if (File.Exists(path))
            {
                RemoveIfStale(path);
            }

            return null;
        }

        try
        {
            using (stream)
            {
                stream.Write(Encoding.UTF8.GetBytes(token));
                stream.Flush(flushToDisk: true);
            }
        }
        catch
        {
            // A lock file without its token would hold everyone off for a whole Hold: remove it.
            File.Delete(path);
            throw;
        }

        return new OwnerFileLock(path, token);
    }

    /// <summary>Releases the lock: deletes the owner file if it is still this holder's.</summary>
    public void Dispose()
    {
        if (_released)
        {
            return;
        }

        _released = true;
        try
        {
            if (File.ReadAllText(_path) == _token)
            {
                File.Delete(_path);
            }
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            // Taken over after our expiry, or the share is gone: the file is not ours to remove, or expires by itself.
        }
    }

    /// <summary>When the holder named in an owner file's text loses it, if the text is whole.</summary>
    private static DateTimeOffset? Expiry(string text)
    {
        string[] parts = text.Split(' ');
        return parts.Length == 3 && DateTimeOffset.TryParse(parts[1], CultureInfo.InvariantCulture, DateTimeStyles.AssumeUniversal | DateTimeStyles.AdjustToUniversal, out DateTimeOffset expiry)
            ? expiry
            : null;
    }

    private static void RemoveIfStale(string path)
    {
        string seen;
        DateTime written;
        try
        {
            seen = File.ReadAllText(path);
            written = File.GetLastWriteTimeUtc(path);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return; // released meanwhile: the next try creates it
        }

        DateTimeOffset now = DateTimeOffset.UtcNow;
        bool stale = Expiry(seen) is DateTimeOffset expiry ? expiry < now : new DateTimeOffset(written, TimeSpan.Zero) + Hold < now;
        if (!stale)
        {
            return;
        }

        string aside = path + "." + Guid.NewGuid().ToString("N") + ".stale";
        try
        {
            File.Move(path, aside);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return; // another worker moved it first
        }

        try
        {
            if (File.ReadAllText(aside) == seen)
            {
                File.Delete(aside);
                return;
            }

            // A new holder took the lock between our read and our move: give its file back.
            File.Move(aside, path, overwrite: false);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            try
            {
                File.Delete(aside);
            }
            catch (Exception f) when (f is IOException or UnauthorizedAccessException)
            {
                // Nothing more to do: a stray *.stale file is ignored by everyone.
            }
        }
    }
}
