using System;
using System.Collections.Generic;
using System.Globalization;

namespace GraviRayTrace.Queue;

/// <summary>Frame lists such as <c>1-100:2,150</c>: single frames and ranges with an optional step, comma-separated.</summary>
public static class FrameList
{
    /// <summary>The most frames a list may name.</summary>
    public const int MaxFrames = 10_000_000;

    /// <summary>Parses a list.</summary>
    /// <param name="text">The list.</param>
    /// <param name="frames">The frames, sorted.</param>
    /// <param name="error">What is wrong, when false.</param>
    /// <returns>True when valid.</returns>
    public static bool TryParse(string text, out SortedSet<int> frames, out string? error)
    {
        ArgumentNullException.ThrowIfNull(text);
        frames = [];
        error = null;
        foreach (string item in text.Split(',', StringSplitOptions.TrimEntries | StringSplitOptions.RemoveEmptyEntries))
        {
            string range = item, step = "1";
            int colon = item.IndexOf(':', StringComparison.Ordinal);
            if (colon >= 0)
            {
                range = item[..colon];
                step = item[(colon + 1)..];
            }

            int dash = range.IndexOf('-', StringComparison.Ordinal);
            string first = dash >= 0 ? range[..dash] : range, last = dash >= 0 ? range[(dash + 1)..] : range;
            if (!int.TryParse(first, NumberStyles.None, CultureInfo.InvariantCulture, out int a)
                || !int.TryParse(last, NumberStyles.None, CultureInfo.InvariantCulture, out int b)
                || !int.TryParse(step, NumberStyles.None, CultureInfo.InvariantCulture, out int s) || s < 1 || b < a)
            {
                error = $"'{item}' is not a frame, a range 'first-last' or 'first-last:step' with first <= last and step >= 1";
                return false;
            }

            for (long f = a; f <= b; f += s)
            {
                frames.Add((int)f);
                if (frames.Count > MaxFrames)
                {
                    error = $"more than {MaxFrames} frames";
                    return false;
                }
            }
        }

        if (frames.Count == 0)
        {
            error = "no frames";
            return false;
        }

        return true;
    }
}
