using System;
using System.IO;
using System.Runtime.InteropServices;

namespace GraviRayTrace.IO;

/// <summary>What a path names, as the file system says (a symbolic link itself, or what it leads to).</summary>
public enum FileKind
{
    /// <summary>Nothing, or a link that leads nowhere.</summary>
    Missing,

    /// <summary>A regular file: the only kind graviray reads or replaces.</summary>
    Regular,

    /// <summary>A folder.</summary>
    Directory,

    /// <summary>A symbolic link (asked without following links).</summary>
    SymbolicLink,

    /// <summary>A FIFO, a device, a socket: opening one may block forever or never end.</summary>
    Special,

    /// <summary>A chain of symbolic links that loops.</summary>
    LinkLoop,
}

/// <summary>
/// Tells regular files from everything else before graviray opens or replaces a path: a FIFO blocks an open
/// forever, /dev/zero never ends, and a rename over /dev/null (as root) replaces the device.
/// </summary>
/// <remarks>
/// .NET's file APIs cannot tell a FIFO or a device from an empty file on Unix (both read as length 0 and
/// attributes Normal), so on Unix the kind comes from stat(2) and lstat(2) through the runtime's own native shim
/// (libSystem.Native, the library .NET's FileStatus uses; its FileStatus struct is platform-neutral). Were the shim
/// not there, the kind falls back to what .NET can see, and the bounded reads still stop a device that never ends.
/// The check and the open are two steps, so a path swapped between them is not caught: the bounded read and the
/// lock are what hold then.
/// </remarks>
public static class FileKinds
{
    private const int ModeTypeMask = 0xF000;
    private const int ModeRegular = 0x8000;
    private const int ModeDirectory = 0x4000;
    private const int ModeLink = 0xA000;
    private const int ErrnoLoopLinux = 40;
    private const int ErrnoLoopMac = 62;

    // Whether the shim is unusable here: absent, or its FileStatus no longer the layout copied below (a runtime
    // update may change a private struct with no compile error); then every answer comes from .NET's own APIs.
    private static bool s_noShim = !ShimAgrees();

    /// <summary>Gets a value indicating whether the kinds, identities and owners come from stat(2) through the shim (false on Windows).</summary>
    public static bool UsesStat => !OperatingSystem.IsWindows() && !s_noShim;

    /// <summary>What a path is.</summary>
    /// <param name="path">The path.</param>
    /// <param name="followLinks">True: what a symbolic link leads to; false: the link itself.</param>
    /// <returns>The kind.</returns>
    public static FileKind Of(string path, bool followLinks)
    {
        ArgumentNullException.ThrowIfNull(path);
        if (OperatingSystem.IsWindows())
        {
            return OfWindows(path, followLinks);
        }

        if (!s_noShim)
        {
            try
            {
                int rc = followLinks ? Native.Stat(path, out Native.FileStatus status) : Native.LStat(path, out status);
                if (rc != 0)
                {
                    int errno = Marshal.GetLastPInvokeError();
                    return errno is ErrnoLoopLinux or ErrnoLoopMac ? FileKind.LinkLoop : FileKind.Missing;
                }

                return (status.Mode & ModeTypeMask) switch
                {
                    ModeRegular => FileKind.Regular,
                    ModeDirectory => FileKind.Directory,
                    ModeLink => FileKind.SymbolicLink,
                    _ => FileKind.Special,
                };
            }
            catch (Exception e) when (e is DllNotFoundException or EntryPointNotFoundException)
            {
                s_noShim = true;
            }
        }

        return OfManaged(path, followLinks);
    }

    /// <summary>
    /// Why a path cannot be read as an input file, or null when it is a regular file (through any links).
    /// </summary>
    /// <param name="path">The path.</param>
    /// <returns>The problem, phrased to follow the path ("not found", "is a folder", ...), or null.</returns>
    public static string? InputProblem(string path) => InputProblem(path, Of(path, followLinks: true));

    private static string? InputProblem(string path, FileKind kind) => kind switch
    {
        FileKind.Regular => null,
        FileKind.Missing => Of(path, followLinks: false) == FileKind.SymbolicLink ? "not found (a symbolic link to nothing)" : "not found",
        FileKind.Directory => "is a folder, not a file",
        FileKind.LinkLoop => "not found (its symbolic links loop)",
        _ => "is a FIFO, device or socket, not a regular file",
    };

    /// <summary>
    /// Why graviray may not write a file at a path, or null when nothing is there or a regular file is (which it
    /// replaces). Only regular files are replaced: never a device, a FIFO, a folder or a symbolic link.
    /// </summary>
    /// <param name="path">The path.</param>
    /// <returns>The problem, phrased to follow the path, or null.</returns>
    public static string? OutputProblem(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        if (OperatingSystem.IsWindows() && IsWindowsDevice(path))
        {
            return "is a device name; graviray writes only regular files";
        }

        return Of(path, followLinks: false) switch
        {
            FileKind.Missing or FileKind.Regular => null,
            FileKind.Directory => "is a folder; name the file to write",
            FileKind.SymbolicLink or FileKind.LinkLoop => "is a symbolic link; graviray replaces only regular files (remove the link, or name its target)",
            _ => "is a FIFO, device or socket; graviray writes only regular files",
        };
    }

    /// <summary>
    /// Reads a whole regular file of at most <paramref name="maxBytes"/>, sharing it with writers and with a replace
    /// (FileShare.ReadWrite | Delete, so that on Windows a worker's File.Replace is not refused while we read).
    /// </summary>
    /// <param name="path">The file.</param>
    /// <param name="maxBytes">The most it may hold.</param>
    /// <returns>Its bytes.</returns>
    /// <exception cref="FileProblemException">It is not a regular file, or is larger.</exception>
    public static byte[] ReadBounded(string path, long maxBytes)
    {
        FileKind kind = Of(path, followLinks: true);
        if (InputProblem(path, kind) is string problem)
        {
            throw new FileProblemException(path, problem) { Missing = kind is FileKind.Missing or FileKind.LinkLoop };
        }

        using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.ReadWrite | FileShare.Delete, 1 << 16);
        var buffer = new MemoryStream();
        byte[] chunk = new byte[1 << 16];
        int read;
        while ((read = stream.Read(chunk, 0, chunk.Length)) > 0)
        {
            if (buffer.Length + read > maxBytes)
            {
                throw new FileProblemException(path, $"is larger than {Size(maxBytes)}");
            }

            buffer.Write(chunk, 0, read);
        }

        return buffer.ToArray();
    }

    /// <summary>A file's owner and group on Unix (through links), or null where unknown.</summary>
    /// <param name="path">The file.</param>
    /// <returns>User and group ids.</returns>
    public static (uint User, uint Group)? Owner(string path)
    {
        if (OperatingSystem.IsWindows() || s_noShim)
        {
            return null;
        }

        try
        {
            return Native.Stat(path, out Native.FileStatus status) == 0 ? (status.Uid, status.Gid) : null;
        }
        catch (Exception e) when (e is DllNotFoundException or EntryPointNotFoundException)
        {
            s_noShim = true;
            return null;
        }
    }

    /// <summary>
    /// Gives a file an owner and group, as far as this process may: root may give any, another user only a group
    /// it is in (chown(2); .NET has no API for it). Failure is not an error.
    /// </summary>
    /// <param name="path">The file.</param>
    /// <param name="owner">User and group ids.</param>
    /// <returns>True when the file now has them.</returns>
    public static bool TrySetOwner(string path, (uint User, uint Group) owner)
    {
        if (OperatingSystem.IsWindows())
        {
            return false;
        }

        try
        {
            return Native.ChangeOwner(path, owner.User, owner.Group) == 0
                || Native.ChangeOwner(path, uint.MaxValue, owner.Group) == 0 && Owner(path) == owner; // -1 keeps the user
        }
        catch (Exception e) when (e is DllNotFoundException or EntryPointNotFoundException)
        {
            return false;
        }
    }

    /// <summary>
    /// The identity of the file a path leads to (through links): its device and inode on Unix, its volume serial
    /// number and file index on Windows. Two paths with one identity are one file, whatever their names: a hard
    /// link, <c>./x</c> against <c>../d/x</c>, or a case-only difference on a case-insensitive share.
    /// </summary>
    /// <param name="path">The path.</param>
    /// <returns>The identity, or null when nothing is there (or it cannot be asked).</returns>
    public static FileId? IdOf(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        if (OperatingSystem.IsWindows())
        {
            return WindowsId(path);
        }

        return UnixId((out Native.FileStatus status) => Native.Stat(path, out status));
    }

    /// <summary>The identity of the file an open handle holds (fstat(2), or the Windows file id).</summary>
    /// <param name="handle">The handle.</param>
    /// <returns>The identity, or null when it cannot be asked.</returns>
    public static FileId? IdOf(Microsoft.Win32.SafeHandles.SafeFileHandle handle)
    {
        ArgumentNullException.ThrowIfNull(handle);
        if (OperatingSystem.IsWindows())
        {
            try
            {
                return WindowsNative.GetFileInformationByHandle(handle, out WindowsNative.ByHandleFileInformation info)
                    ? new FileId(info.VolumeSerialNumber, ((ulong)info.FileIndexHigh << 32) | info.FileIndexLow)
                    : null;
            }
            catch (Exception e) when (e is EntryPointNotFoundException or DllNotFoundException)
            {
                return null;
            }
        }

        return UnixId((out Native.FileStatus status) => Native.FStat(handle, out status));
    }

    private delegate int StatCall(out Native.FileStatus status);

    /// <summary>Device and inode from a stat call of the runtime's shim, or null (no such file, or no shim).</summary>
    private static FileId? UnixId(StatCall stat)
    {
        if (s_noShim)
        {
            return null;
        }

        try
        {
            return stat(out Native.FileStatus status) == 0 ? new FileId((ulong)status.Dev, (ulong)status.Ino) : null;
        }
        catch (Exception e) when (e is DllNotFoundException or EntryPointNotFoundException)
        {
            s_noShim = true;
            return null;
        }
    }

    /// <summary>What stat(2) says of a path's size and modification time, for the test that guards the shim's layout.</summary>
    /// <param name="path">The path.</param>
    /// <returns>Size, modification time in Unix seconds, mode and inode; null where there is no shim.</returns>
    internal static (long Size, long MTime, int Mode, long Inode)? StatForLayoutCheck(string path)
    {
        if (OperatingSystem.IsWindows() || s_noShim)
        {
            return null;
        }

        return Native.Stat(path, out Native.FileStatus status) == 0 ? (status.Size, status.MTime, status.Mode, status.Ino) : null;
    }

    private static FileId? WindowsId(string path)
    {
        try
        {
            using Microsoft.Win32.SafeHandles.SafeFileHandle handle = File.OpenHandle(path, FileMode.Open, FileAccess.Read, FileShare.ReadWrite | FileShare.Delete);
            return IdOf(handle);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return null;
        }
    }

    private static string Size(long bytes) => bytes >= 1 << 20 ? $"{bytes >> 20} MiB" : $"{bytes} bytes";

    /// <summary>CON, PRN, AUX, NUL, COM0-9, LPT0-9 (with any extension) and the \\.\ device namespace.</summary>
    private static bool IsWindowsDevice(string path)
    {
        if (path.StartsWith(@"\\.\", StringComparison.Ordinal) || path.StartsWith(@"\\?\GLOBALROOT", StringComparison.OrdinalIgnoreCase))
        {
            return true;
        }

        string name = Path.GetFileName(path);
        int dot = name.IndexOf('.', StringComparison.Ordinal);
        string stem = (dot >= 0 ? name[..dot] : name).TrimEnd(' ').ToUpperInvariant();
        return stem is "CON" or "PRN" or "AUX" or "NUL" or "CONIN$" or "CONOUT$"
            || (stem.Length == 4 && (stem.StartsWith("COM", StringComparison.Ordinal) || stem.StartsWith("LPT", StringComparison.Ordinal)) && char.IsAsciiDigit(stem[3]));
    }

    private static FileKind OfWindows(string path, bool followLinks)
    {
        if (IsWindowsDevice(path))
        {
            return FileKind.Special;
        }

        return OfManaged(path, followLinks);
    }

    private static FileKind OfManaged(string path, bool followLinks)
    {
        var info = new FileInfo(path);
        if (!info.Exists && !System.IO.Directory.Exists(path) && info.LinkTarget is null)
        {
            return FileKind.Missing;
        }

        if (info.LinkTarget is not null)
        {
            if (!followLinks)
            {
                return FileKind.SymbolicLink;
            }

            try
            {
                FileSystemInfo? target = info.ResolveLinkTarget(returnFinalTarget: true);
                if (target is null || !target.Exists)
                {
                    return FileKind.Missing;
                }

                return target.Attributes.HasFlag(FileAttributes.Directory) ? FileKind.Directory : FileKind.Regular;
            }
            catch (IOException)
            {
                return FileKind.LinkLoop;
            }
        }

        return info.Exists ? FileKind.Regular : FileKind.Directory;
    }

    private static class WindowsNative
    {
        [DllImport("kernel32.dll", SetLastError = true)]
        [return: MarshalAs(UnmanagedType.Bool)]
        public static extern bool GetFileInformationByHandle(Microsoft.Win32.SafeHandles.SafeFileHandle file, out ByHandleFileInformation information);

        /// <summary>BY_HANDLE_FILE_INFORMATION (fileapi.h).</summary>
        [StructLayout(LayoutKind.Sequential)]
        public struct ByHandleFileInformation
        {
            public uint FileAttributes;
            // Three FILETIMEs, each two DWORDs: aligned to 4 bytes, so not longs (which would align to 8).
            public uint CreationTimeLow;
            public uint CreationTimeHigh;
            public uint LastAccessTimeLow;
            public uint LastAccessTimeHigh;
            public uint LastWriteTimeLow;
            public uint LastWriteTimeHigh;
            public uint VolumeSerialNumber;
            public uint FileSizeHigh;
            public uint FileSizeLow;
            public uint NumberOfLinks;
            public uint FileIndexHigh;
            public uint FileIndexLow;
        }
    }

    /// <summary>
    /// Whether the shim answers, and in the layout of <see cref="Native.FileStatus"/>: its mode, size and time of the
    /// running executable and of its folder are what .NET's public APIs say (File.GetUnixFileMode, FileInfo.Length,
    /// LastWriteTimeUtc). A shifted layout moves those fields, so it fails here, once a process, before any answer.
    /// </summary>
    /// <returns>True when the shim can be used.</returns>
    private static bool ShimAgrees()
    {
        if (OperatingSystem.IsWindows() || Environment.ProcessPath is not string executable)
        {
            return false;
        }

        try
        {
            string? folder = Path.GetDirectoryName(executable);
            return folder is not null && Agrees(executable, ModeRegular, new FileInfo(executable)) && Agrees(folder, ModeDirectory, new DirectoryInfo(folder));
        }
        catch (Exception e) when (e is DllNotFoundException or EntryPointNotFoundException or IOException or UnauthorizedAccessException)
        {
            return false;
        }

        static bool Agrees(string path, int type, FileSystemInfo info)
        {
            if (Native.Stat(path, out Native.FileStatus status) != 0 || (status.Mode & ModeTypeMask) != type)
            {
                return false;
            }

            long seconds = new DateTimeOffset(info.LastWriteTimeUtc).ToUnixTimeSeconds();
            bool sizeAgrees = info is not FileInfo file || status.Size == file.Length;
            return sizeAgrees && (status.Mode & 0xFFF) == (int)File.GetUnixFileMode(path) && status.MTime == seconds;
        }
    }

    private static class Native
    {
        [DllImport("libSystem.Native", EntryPoint = "SystemNative_Stat", SetLastError = true)]
        public static extern int Stat([MarshalAs(UnmanagedType.LPUTF8Str)] string path, out FileStatus status);

        [DllImport("libSystem.Native", EntryPoint = "SystemNative_FStat", SetLastError = true)]
        public static extern int FStat(Microsoft.Win32.SafeHandles.SafeFileHandle file, out FileStatus status);

        [DllImport("libSystem.Native", EntryPoint = "SystemNative_LStat", SetLastError = true)]
        public static extern int LStat([MarshalAs(UnmanagedType.LPUTF8Str)] string path, out FileStatus status);

        [DllImport("libc", EntryPoint = "chown", SetLastError = true)]
        public static extern int ChangeOwner([MarshalAs(UnmanagedType.LPUTF8Str)] string path, uint user, uint group);

        /// <summary>System.Native's FileStatus (src/native/libs/System.Native/pal_io.h): the same on every platform.</summary>
        [StructLayout(LayoutKind.Sequential)]
        public struct FileStatus
        {
            public int Flags;
            public int Mode;
            public uint Uid;
            public uint Gid;
            public long Size;
            public long ATime;
            public long ATimeNsec;
            public long MTime;
            public long MTimeNsec;
            public long CTime;
            public long CTimeNsec;
            public long BirthTime;
            public long BirthTimeNsec;
            public long Dev;
            public long RDev;
            public long Ino;
            public uint UserFlags;
        }
    }
}

/// <summary>The identity of a file: which volume, and which file on it (device and inode, or the Windows file id).</summary>
/// <param name="Volume">The device or volume serial number.</param>
/// <param name="File">The inode or file index.</param>
public readonly record struct FileId(ulong Volume, ulong File);

/// <summary>A path that is not what graviray may read or write: names the path and what it is.</summary>
public sealed class FileProblemException : IOException
{
    /// <summary>Creates the exception.</summary>
    public FileProblemException()
    {
        Path = string.Empty;
        Problem = string.Empty;
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    public FileProblemException(string message)
        : base(message)
    {
        Path = string.Empty;
        Problem = message;
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public FileProblemException(string message, Exception innerException)
        : base(message, innerException)
    {
        Path = string.Empty;
        Problem = message;
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="path">The path.</param>
    /// <param name="problem">What is wrong with it ("is a folder", ...).</param>
    public FileProblemException(string path, string problem)
        : base($"{path}: {problem}")
    {
        Path = path;
        Problem = problem;
    }

    /// <summary>Gets the path.</summary>
    public string Path { get; }

    /// <summary>Gets what is wrong with it.</summary>
    public string Problem { get; }

    /// <summary>Gets a value indicating whether the problem is that nothing is there.</summary>
    public bool Missing { get; init; }
}
