using System;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Cli;

/// <summary>
/// The checks every file-writing option makes before any work, so that a bad path is an exit-2 error naming the
/// option rather than a failure after the work (or one naming an internal temporary file).
/// </summary>
internal static class OutputFiles
{
    /// <summary>The name that means standard output, where an option allows it.</summary>
    public const string StandardOutput = "-";

    /// <summary>Whether the option's value was "-".</summary>
    /// <param name="file">The option's value.</param>
    /// <returns>True for standard output.</returns>
    public static bool IsStandardOutput(FileSystemInfo file) => file.ToString() == StandardOutput;

    /// <summary>
    /// Checks that <paramref name="file"/> may be written: its folder exists, nothing is at the path or a regular
    /// file is (a folder, a symbolic link, a FIFO or a device is never replaced), and it is none of a film's own files:
    /// the files of <paramref name="film"/> where the command reads one, and in any case no control file or lock of
    /// one (whatever film it belongs to).
    /// </summary>
    /// <param name="option">The option, for the message ("--output").</param>
    /// <param name="file">The path.</param>
    /// <param name="film">The files of the film the command reads, if it reads one.</param>
    /// <exception cref="UsageException">It may not.</exception>
    public static void Check(string option, FileInfo file, FilmFiles? film = null)
    {
        if (file.ToString() == StandardOutput)
        {
            throw new UsageException($"{option}: this option cannot write to standard output ('-'); name a file");
        }

        if (FileKinds.OutputProblem(file.FullName) is string problem)
        {
            throw new UsageException($"{option}: {file.FullName} {problem}");
        }

        if (file.Directory is { Exists: false } folder)
        {
            throw new UsageException($"{option}: folder does not exist: {folder.FullName}");
        }

        if (film?.Clash(file.FullName) is string clash)
        {
            throw new UsageException($"{option}: {file.FullName} {clash}; graviray never writes an output over a film's own files: name another file");
        }

        if (FarmFileProblem(file.FullName) is string farm)
        {
            throw new UsageException($"{option}: {file.FullName} {farm}; graviray never writes an output over a film's own files: name another file");
        }
    }

    /// <summary>
    /// Whether an existing file is a control file or the lock of one, of any film: a lock replaced by another file
    /// splits the workers between two inodes, and a control file replaced loses its film.
    /// </summary>
    private static string? FarmFileProblem(string path)
    {
        if (FileKinds.Of(path, followLinks: false) != FileKind.Regular)
        {
            return null;
        }

        foreach (string suffix in new[] { ".lock", ".lock.owner", ".lock.fallback" })
        {
            if (path.EndsWith(suffix, System.StringComparison.OrdinalIgnoreCase) && File.Exists(path[..^suffix.Length]))
            {
                return $"is the lock of the control file {path[..^suffix.Length]}";
            }
        }

        try
        {
            // Text files only, of at most 64 MiB, as a control file is: a look at the first 4 KiB passes over an MP4 or a
            // PNG (NUL bytes, or no UTF-8) without reading it whole.
            if (new FileInfo(path).Length <= ControlStore.MaxBytes && LooksLikeText(path))
            {
                // Parsed as the queue parses it, and with a header as a film's: a size, a rate and a quality (a PNG
                // or a short text can parse as a film with no frames).
                ControlFile file = ControlFile.Parse(new System.Text.UTF8Encoding(false, throwOnInvalidBytes: true).GetString(FileKinds.ReadBounded(path, ControlStore.MaxBytes)), path);
                string[] size = file.Header[2].Text.Split(' ', System.StringSplitOptions.RemoveEmptyEntries);
                if (size.Length == 2 && size.All(s => s.All(char.IsAsciiDigit))
                    && double.TryParse(file.Header[3].Text, System.Globalization.NumberStyles.Float, System.Globalization.CultureInfo.InvariantCulture, out _)
                    && System.Enum.TryParse(file.Header[4].Text.Trim(), ignoreCase: true, out Rendering.QualityMode _))
                {
                    return "is a control file";
                }
            }
        }
        catch (System.Exception e) when (e is ControlFileException or IOException or System.UnauthorizedAccessException or System.Text.DecoderFallbackException)
        {
            // Not a control file (or not readable, which the write itself will report).
        }

        return null;
    }

    private static bool LooksLikeText(string path)
    {
        byte[] head = new byte[4096];
        int read;
        using (var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.ReadWrite | FileShare.Delete))
        {
            read = stream.ReadAtLeast(head, head.Length, throwOnEndOfStream: false);
        }

        System.ReadOnlySpan<byte> text = head.AsSpan(0, read);
        return !text.Contains((byte)0) && System.Text.Unicode.Utf8.IsValid(text[..System.Math.Max(0, read - 4)]);
    }
}
