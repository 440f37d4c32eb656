using System;
using System.Collections.Generic;

namespace GraviRayTrace.Scenes;

/// <summary>
/// What a scene shows. Each flag switches on work that is skipped entirely when it is off: no disc means no
/// crossing checks, no redshift or beaming means no frequency shift is computed.
/// </summary>
[Flags]
public enum Effects
{
    /// <summary>Black sky, no disc: the shadow alone.</summary>
    None = 0,

    /// <summary>The sky texture, looked up by the asymptotic direction (else black).</summary>
    Sky = 1,

    /// <summary>The thin disc (else none: pure lensing of the sky).</summary>
    Disc = 2,

    /// <summary>Colours shifted by g, the frequency ratio between the Keplerian disc element and the camera.</summary>
    Redshift = 4,

    /// <summary>Disc intensity scaled by g^4.</summary>
    Beaming = 8,

    /// <summary>The disc drawn as a Novikov-Thorne blackbody in true colour instead of its texture.</summary>
    Blackbody = 16,

    /// <summary>
    /// The 2015 program's translucent disc: a ray passes through the disc, and each crossing's colour is laid over
    /// what lies behind it (the sky, the shadow, further crossings), so lensed images show through.
    /// </summary>
    Translucent = 32,
}

/// <summary>Parsing and naming of <see cref="Effects"/> lists such as "sky,disc,redshift".</summary>
public static class EffectNames
{
    private static readonly (string Name, Effects Flag)[] s_names =
    [
        ("sky", Effects.Sky),
        ("disc", Effects.Disc),
        ("redshift", Effects.Redshift),
        ("beaming", Effects.Beaming),
        ("blackbody", Effects.Blackbody),
        ("translucent", Effects.Translucent),
    ];

    /// <summary>Gets the known effect names.</summary>
    public static IEnumerable<string> Names
    {
        get
        {
            foreach ((string name, Effects _) in s_names)
            {
                yield return name;
            }
        }
    }

    /// <summary>Parses a comma-separated list ("none" or empty for no effects).</summary>
    /// <param name="text">The list.</param>
    /// <param name="effects">The flags.</param>
    /// <param name="error">What is wrong, when false.</param>
    /// <returns>True when every name is known.</returns>
    public static bool TryParse(string text, out Effects effects, out string? error)
    {
        ArgumentNullException.ThrowIfNull(text);
        effects = Effects.None;
        error = null;
        foreach (string part in text.Split(',', StringSplitOptions.TrimEntries | StringSplitOptions.RemoveEmptyEntries))
        {
            if (part.Equals("none", StringComparison.OrdinalIgnoreCase))
            {
                continue;
            }

            bool found = false;
            foreach ((string name, Effects flag) in s_names)
            {
                if (part.Equals(name, StringComparison.OrdinalIgnoreCase))
                {
                    effects |= flag;
                    found = true;
                }
            }

            if (!found)
            {
                error = $"unknown effect '{part}' (known: {string.Join(", ", Names)}, none)";
                return false;
            }
        }

        return true;
    }

    /// <summary>Formats flags as a list.</summary>
    /// <param name="effects">The flags.</param>
    /// <returns>For example "sky,disc".</returns>
    public static string Format(Effects effects)
    {
        var parts = new List<string>();
        foreach ((string name, Effects flag) in s_names)
        {
            if ((effects & flag) != 0)
            {
                parts.Add(name);
            }
        }

        return parts.Count == 0 ? "none" : string.Join(",", parts);
    }
}
