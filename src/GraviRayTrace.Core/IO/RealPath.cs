using System;
using System.Collections.Generic;
using System.IO;

namespace GraviRayTrace.IO;

/// <summary>
/// A path with every symbolic link (and Windows junction) in it resolved, component by component, as realpath(3)
/// does: what "inside the control file's folder" must be judged on. Checking only the last component lets
/// <c>scenes/frames</c> out when <c>scenes</c> is a link to a folder elsewhere.
/// </summary>
/// <remarks>
/// Components that do not exist yet are kept as they are (a frames folder not yet made), and on Unix <c>..</c> is
/// applied to what the link before it leads to, as the kernel does. graviray itself opens paths made full by
/// <see cref="Path.GetFullPath(string)"/>, whose <c>..</c> are gone by then, so both readings agree on them. The check and a later open are two steps, so a link
/// planted between them is not caught here; what holds then is that only the control file's owner can plant one in
/// its folder.
/// </remarks>
public static class RealPath
{
    /// <summary>Links followed before the path is taken as a loop (Linux's own limit).</summary>
    private const int MaxLinks = 40;

    /// <summary>Resolves every link in a path.</summary>
    /// <param name="path">The path (relative paths start from the working folder).</param>
    /// <returns>The full path with no link in it.</returns>
    /// <exception cref="FileProblemException">Its links loop (or are more than 40 deep).</exception>
    public static string Of(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        // On Unix a ".." after a link leaves the link's target, not the folder the link is in, so the path is not
        // normalised before its links are resolved (GetFullPath would drop "abs/.." before seeing that abs is a link).
        // Windows resolves ".." by name, before any link, as GetFullPath does.
        string full = OperatingSystem.IsWindows() || Path.IsPathRooted(path) && !path.Contains("..", StringComparison.Ordinal) ? Path.GetFullPath(path)
            : Path.IsPathRooted(path) ? path
            : Path.Combine(Environment.CurrentDirectory, path);
        string root = Path.GetPathRoot(full) ?? string.Empty;
        var left = new Stack<string>();
        PushParts(left, full[root.Length..]);
        string current = root;
        int links = 0;
        while (left.Count > 0)
        {
            string part = left.Pop();
            if (part == ".")
            {
                continue;
            }

            if (part == "..")
            {
                current = Path.GetDirectoryName(current) ?? current;
                continue;
            }

            string next = Path.Combine(current, part);
            string? target = LinkTarget(next);
            if (target is null)
            {
                current = next;
                continue;
            }

            if (++links > MaxLinks)
            {
                throw new FileProblemException(full, "not found (its symbolic links loop)") { Missing = true };
            }

            // A relative target starts from the link's own folder; an absolute one starts again from its root.
            string resolved = Path.IsPathRooted(target) ? target : Path.Combine(current, target);
            string targetRoot = Path.GetPathRoot(resolved) ?? string.Empty;
            PushParts(left, resolved[targetRoot.Length..]);
            current = targetRoot;
        }

        return current;
    }

    /// <summary>Whether <paramref name="target"/> lies inside <paramref name="folder"/> (or is it), both as real paths.</summary>
    /// <param name="folder">The folder.</param>
    /// <param name="target">The path.</param>
    /// <returns>True when inside.</returns>
    public static bool IsInside(string folder, string target)
    {
        string relative = Path.GetRelativePath(Of(folder), Of(target));
        return !(relative == ".." || relative.StartsWith(".." + Path.DirectorySeparatorChar, StringComparison.Ordinal)
            || relative.StartsWith("../", StringComparison.Ordinal) || Path.IsPathRooted(relative));
    }

    private static void PushParts(Stack<string> left, string relative)
    {
        string[] parts = relative.Split([Path.DirectorySeparatorChar, Path.AltDirectorySeparatorChar], StringSplitOptions.RemoveEmptyEntries);
        for (int i = parts.Length - 1; i >= 0; i--)
        {
            left.Push(parts[i]);
        }
    }

    private static string? LinkTarget(string path)
    {
        try
        {
            return new FileInfo(path).LinkTarget;
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return null; // not there, or not ours to read: taken as it is
        }
    }
}
