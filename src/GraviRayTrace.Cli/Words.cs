using System.Globalization;

namespace GraviRayTrace.Cli;

/// <summary>The words of the CLI's messages that depend on a count.</summary>
internal static class Words
{
    /// <summary>"1 frame", "2 frames".</summary>
    /// <param name="count">The count.</param>
    /// <param name="noun">The noun in the singular (one that takes an s).</param>
    /// <returns>The text.</returns>
    public static string Plural(long count, string noun) => string.Create(CultureInfo.InvariantCulture, $"{count} {noun}{(count == 1 ? string.Empty : "s")}");
}
