using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Jobs;

/// <summary>
/// The files a film is made of and that no output of graviray may replace: the control file, its lock and the lock's
/// owner and fallback files, the scene file or generator assembly of line 1, the textures, and every frame's PNG.
/// An output that is one of them (a video written over the control file, a sheet over a frame) destroys the farm
/// with exit 0, so every command that writes a file while it reads a film asks <see cref="Clash"/> first.
/// </summary>
/// <remarks>
/// Compared by real path (every link resolved), ignoring case because SMB shares ignore it even when mounted on
/// Linux, and, for a path that exists, by file identity (device and inode, or the Windows file id), so that
/// <c>./c.control</c>, <c>../x/c.control</c>, a case-only difference and a hard link are all caught. A frame not yet
/// rendered is protected by its name in the output folder.
/// </remarks>
public sealed class FilmFiles
{
    private readonly List<(string Path, string What)> _files;
    private readonly string _outputFolder;
    private readonly Dictionary<string, int> _frameNames;
    private readonly Func<int, string> _framePath;

    private FilmFiles(List<(string Path, string What)> files, string outputFolder, Dictionary<string, int> frameNames, Func<int, string> framePath)
    {
        _files = files;
        _outputFolder = outputFolder;
        _frameNames = frameNames;
        _framePath = framePath;
    }

    /// <summary>The files of a compiled control file.</summary>
    /// <param name="job">The job.</param>
    /// <param name="file">Its frame lines.</param>
    /// <returns>The files.</returns>
    public static FilmFiles Of(RenderJob job, ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(file);
        var files = new List<(string, string)>
        {
            (job.Path, "the control file"),
            (job.Path + ".lock", "the control file's lock"),
            (job.Path + ".lock.owner", "the control file's lock"),
            (job.Path + ".lock.fallback", "the control file's lock marker"),
        };
        if (job.GeneratorFile is string generator)
        {
            files.Add((generator, job.Generator is KeyframeSceneGenerator ? "the film's scene file" : "the film's generator assembly"));
        }

        foreach (string? texture in new[] { job.BaseScene.SkyTexture, job.BaseScene.DiscTexture })
        {
            if (texture is not null)
            {
                files.Add((texture, "a texture of the film"));
            }
        }

        var names = new Dictionary<string, int>(StringComparer.OrdinalIgnoreCase);
        foreach (int frame in file.Frames.Keys)
        {
            names[Path.GetFileName(job.FramePath(frame))] = frame;
        }

        return new FilmFiles(files, job.OutputFolder, names, job.FramePath);
    }

    /// <summary>Files a command reads that are no film's (a scene file charted on its own, say).</summary>
    /// <param name="files">Each file's path and what it is ("the scene file").</param>
    /// <returns>The files.</returns>
    public static FilmFiles OfInputs(params (string Path, string What)[] files)
    {
        ArgumentNullException.ThrowIfNull(files);
        return new FilmFiles([.. files], string.Empty, [], _ => string.Empty);
    }

    /// <summary>What of the film a path would replace, or null when it is none of its files.</summary>
    /// <param name="target">The path an output would be written to.</param>
    /// <returns>"is the control file (/x/c.control)", or null.</returns>
    public string? Clash(string target)
    {
        ArgumentNullException.ThrowIfNull(target);
        string real = Real(target);
        FileId? id = FileKinds.IdOf(target);
        foreach ((string path, string what) in _files)
        {
            if (string.Equals(Real(path), real, StringComparison.OrdinalIgnoreCase) || (id is not null && FileKinds.IdOf(path) == id))
            {
                return $"is {what}{Named(path, target)}";
            }
        }

        if (_outputFolder.Length > 0 && string.Equals(Path.GetDirectoryName(real), Real(_outputFolder), StringComparison.OrdinalIgnoreCase)
            && _frameNames.TryGetValue(Path.GetFileName(real), out int named))
        {
            return string.Create(CultureInfo.InvariantCulture, $"is frame {named} of the film{Named(_framePath(named), target)}");
        }

        if (id is not null)
        {
            // A hard link to a frame, under another name or in another folder.
            foreach (int frame in _frameNames.Values.Where(f => FileKinds.IdOf(_framePath(f)) == id))
            {
                return string.Create(CultureInfo.InvariantCulture, $"is frame {frame} of the film ({_framePath(frame)}, under another name)");
            }
        }

        return null;
    }

    /// <summary>" (the path)" where the target was named otherwise, so the message shows what it really is.</summary>
    private static string Named(string path, string target) =>
        string.Equals(Path.GetFullPath(path), Path.GetFullPath(target), StringComparison.Ordinal) ? string.Empty : $" ({path})";

    private static string Real(string path)
    {
        try
        {
            return RealPath.Of(path);
        }
        catch (FileProblemException)
        {
            return Path.GetFullPath(path);
        }
    }
}
