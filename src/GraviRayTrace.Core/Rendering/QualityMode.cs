namespace GraviRayTrace.Rendering;

/// <summary>
/// How many rays a frame spends, the 2015 program's four levels with its bugs fixed (sub-pixel offsets are
/// real offsets, so supersamples are distinct rays).
/// </summary>
public enum QualityMode
{
    /// <summary>One ray per 4 x 4 block (its top-left pixel), filling the block.</summary>
    Low = 0,

    /// <summary>
    /// Low's rays, then every block whose four corner colours differ by more than the threshold, and every block
    /// of the last column and row, is traced per pixel; the others are interpolated between their corners.
    /// </summary>
    Medium = 1,

    /// <summary>Medium, then every pixel that differs from a neighbour by more than the threshold gets 4 rays on a 2 x 2 sub-pixel grid.</summary>
    High = 2,

    /// <summary>16 rays per pixel on a 4 x 4 sub-pixel grid.</summary>
    UltraHigh = 3,
}
