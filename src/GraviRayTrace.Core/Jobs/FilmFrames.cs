using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Jobs;

/// <summary>
/// The frames of a control file in film order, each finished with its PNG in place, finished with a PNG that is
/// not a whole PNG of the film's size (broken), or missing: what a video or a preview is assembled from, whatever
/// the frame numbers are (0, 57, 114, ... included).
/// </summary>
/// <param name="Present">Finished frames whose PNG passes <see cref="PngCheck"/>, in order, with their paths.</param>
/// <param name="Missing">Frames not finished, or whose PNG is not there, in order.</param>
/// <param name="Broken">Finished frames whose file is there but is no PNG of the film's size (or a link), in order.</param>
public sealed record FilmFrames(IReadOnlyList<(int Frame, string Png)> Present, IReadOnlyList<int> Missing, IReadOnlyList<BrokenFrame> Broken)
{
    /// <summary>Gets how many frames the control file marks finished, whatever their PNGs are.</summary>
    public int Finished { get; init; }

    /// <summary>Collects the frames of a job's control file, checking each finished frame's PNG (its two ends only).</summary>
    /// <param name="job">The compiled control file.</param>
    /// <param name="file">Its frame lines.</param>
    /// <returns>The frames.</returns>
    public static FilmFrames Of(RenderJob job, ControlFile file)
    {
        ArgumentNullException.ThrowIfNull(job);
        ArgumentNullException.ThrowIfNull(file);
        var present = new List<(int, string)>();
        var missing = new List<int>();
        var broken = new List<BrokenFrame>();
        foreach ((int frame, FrameEntry entry) in file.Frames)
        {
            string png = job.FramePath(frame);
            if (entry.Status != FrameStatus.Finished)
            {
                missing.Add(frame);
            }
            else if (PngCheck.Problem(png, job.Render.Width, job.Render.Height) is not string problem)
            {
                present.Add((frame, png));
            }
            else if (FileKinds.Of(png, followLinks: false) == FileKind.Missing)
            {
                missing.Add(frame);
            }
            else
            {
                broken.Add(new BrokenFrame(frame, png, problem));
            }
        }

        return new FilmFrames(present, missing, broken) { Finished = file.Frames.Count(f => f.Value.Status == FrameStatus.Finished) };
    }

    /// <summary>The broken frames as a message: "frame 3: frames/frame00003.png is empty; ..." (at most a few).</summary>
    /// <param name="most">The most frames to name; the rest are counted.</param>
    /// <returns>The text.</returns>
    public string BrokenList(int most = 5) =>
        string.Join("; ", Broken.Take(most).Select(b => string.Create(CultureInfo.InvariantCulture, $"frame {b.Frame}: {b.Png} {b.Problem}")))
        + (Broken.Count > most ? string.Create(CultureInfo.InvariantCulture, $"; and {Broken.Count - most} more") : string.Empty);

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
        foreach (int frame in Present.Select(p => p.Frame).Concat(Missing).Concat(Broken.Select(b => b.Frame)).Order())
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

/// <summary>A finished frame whose file is no whole PNG of the film's size.</summary>
/// <param name="Frame">The frame.</param>
/// <param name="Png">Its path.</param>
/// <param name="Problem">What it is instead, phrased to follow the path.</param>
public sealed record BrokenFrame(int Frame, string Png, string Problem);
