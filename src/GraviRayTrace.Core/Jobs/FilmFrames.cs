using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Jobs;

/// <summary>
/// The frames of a control file in film order, each finished with its PNG in place or missing: what a video or a
/// preview is assembled from, whatever the frame numbers are (0, 57, 114, ... included).
/// </summary>
/// <param name="Present">Finished frames whose PNG is a regular file, in order, with their paths.</param>
/// <param name="Missing">Frames not finished, or whose PNG is not there, in order.</param>
public sealed record FilmFrames(IReadOnlyList<(int Frame, string Png)> Present, IReadOnlyList<int> Missing)
{
    /// <summary>Collects the frames of a job's control file.</summary>
    /// <param name="job">The compiled control file.</param>
    /// <param name="file">Its frame lines.</param>
    /// <returns>The frames.</returns>
    public static FilmFrames Of(RenderJob job, ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(file);
        var present = new List<(int, string)>();
        var missing = new List<int>();
        foreach ((int frame, FrameEntry entry) in file.Frames)
        {
            string png = job.FramePath(frame);
            if (entry.Status == FrameStatus.Finished && FileKinds.Of(png, followLinks: true) == FileKind.Regular)
            {
                present.Add((frame, png));
            }
            else
            {
                missing.Add(frame);
            }
        }

        return new FilmFrames(present, missing);
    }

    /// <summary>
    /// The missing frames as ranges of the film: "3-7, 12, 456-969" where a range holds every frame the control
    /// file lists between its ends (so frames 456, 513, ... 969 of a file that lists every 57th are one range).
    /// </summary>
    /// <param name="most">The most ranges to list; the rest are counted.</param>
    /// <returns>The text.</returns>
    public string MissingRanges(int most = 20)
    {
        var order = new Dictionary<int, int>();
        int at = 0;
        foreach (int frame in Present.Select(p => p.Frame).Concat(Missing).Order())
        {
            order[frame] = at++;
        }

        var ranges = new List<string>();
        for (int i = 0; i < Missing.Count;)
        {
            int j = i;
            while (j + 1 < Missing.Count && order[Missing[j + 1]] == order[Missing[j]] + 1)
            {
                j++;
            }

            IReadOnlyList<int> frames = Missing;

            ranges.Add(i == j ? frames[i].ToString(CultureInfo.InvariantCulture) : string.Create(CultureInfo.InvariantCulture, $"{frames[i]}-{frames[j]}"));
            i = j + 1;
        }

        return ranges.Count <= most
            ? string.Join(", ", ranges)
            : string.Join(", ", ranges.Take(most)) + string.Create(CultureInfo.InvariantCulture, $" and {ranges.Count - most} more ranges");
    }

    /// <summary>Up to <paramref name="count"/> present frames spread evenly from the first to the last.</summary>
    /// <param name="count">How many.</param>
    /// <returns>The frames, in order.</returns>
    public IReadOnlyList<(int Frame, string Png)> Spread(int count)
    {
        if (count >= Present.Count)
        {
            return Present;
        }

        return Enumerable.Range(0, count).Select(i => Present[count == 1 ? 0 : (int)Math.Round(i * (Present.Count - 1) / (double)(count - 1))]).ToList();
    }
}
