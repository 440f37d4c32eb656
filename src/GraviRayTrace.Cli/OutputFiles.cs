using System.IO;
using GraviRayTrace.IO;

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
    /// Checks that <paramref name="file"/> may be written: its folder exists, and nothing is at the path or a regular
    /// file is (a folder, a symbolic link, a FIFO or a device is never replaced).
    /// </summary>
    /// <param name="option">The option, for the message ("--output").</param>
    /// <param name="file">The path.</param>
    /// <exception cref="UsageException">It may not.</exception>
    public static void Check(string option, FileInfo file)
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
    }
}
