namespace GraviRayTrace.Tracing;

/// <summary>The register widths a packet of rays can run in (<see cref="TraceSettings.Packets"/>). Results do not depend on it.</summary>
public enum PacketWidth
{
    /// <summary>One ray at a time (no packets).</summary>
    None,

    /// <summary>Sixteen lanes in eight 128-bit registers.</summary>
    Eight128,

    /// <summary>Sixteen lanes in four 256-bit registers.</summary>
    Four256,

    /// <summary>Sixteen lanes in two 512-bit registers.</summary>
    Two512,
}
