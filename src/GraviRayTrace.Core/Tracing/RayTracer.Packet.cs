using System;
using System.Runtime.Intrinsics;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Tracing;

/// <summary>
/// The door to the packet tracer (<see cref="PacketTracer{TLanes}"/>): rays in packets of sixteen, in two AVX-512
/// registers where the processor has AVX-512, else in four 256-bit registers (AVX2), else one ray at a time; eight
/// 128-bit registers (NEON, SSE) on request. Every ray's result is the scalar tracer's, bit for bit, in every width.
/// </summary>
public static partial class RayTracer
{
    /// <summary>
    /// Gets the machine's width: AVX-512, else AVX2, else one ray at a time. AVX-512 is taken wherever the processor has
    /// it, also where the runtime prefers 256-bit vectors by default (<see cref="Vector512.IsHardwareAccelerated"/>
    /// false): the Vector512 operations still run in AVX-512 registers there, and were as fast as 256-bit registers or
    /// faster in most of the runs on such a Xeon (docs/speed-history.md). 128-bit registers are not chosen by default:
    /// on x64 sixteen lanes in eight of them ran at 0.55 times one ray at a time (the registers spill), and on Arm64
    /// (NEON, twice the registers) they are not measured yet (<c>graviray bench film --packets 128</c> against
    /// <c>--packets off</c> would tell).
    /// </summary>
    public static PacketWidth MachineWidth =>
        Lanes512.IsHardwareAccelerated ? PacketWidth.Two512
        : Lanes256.IsHardwareAccelerated ? PacketWidth.Four256
        : PacketWidth.None;

    /// <summary>What packets of a width run in on this machine, for reports.</summary>
    /// <param name="width">The width.</param>
    /// <returns>A phrase.</returns>
    public static string PacketDescription(PacketWidth width) => width switch
    {
        PacketWidth.Two512 => "16 lanes in two AVX-512 registers" + (Lanes512.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        PacketWidth.Four256 => "16 lanes in four 256-bit registers" + (Lanes256.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        PacketWidth.Eight128 => "16 lanes in eight 128-bit registers" + (Lanes128.IsHardwareAccelerated ? string.Empty : " (emulated in software here: slow)"),
        _ => "none: rays are traced one at a time",
    };

    /// <summary>
    /// Traces many rays of one frame: in packets of the settings' width (<see cref="TraceSettings.Packets"/>, the
    /// machine's by default), else one by one.
    /// </summary>
    /// <param name="starts">The rays.</param>
    /// <param name="bounds">What ends them (one frame's).</param>
    /// <param name="settings">Tolerance, budget and packet width.</param>
    /// <param name="results">One result per ray, in order.</param>
    public static void TraceMany(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results)
    {
        if (results.Length < starts.Length)
        {
            throw new ArgumentException("need a result per ray", nameof(results));
        }

        PacketWidth width = starts.Length >= 2 ? settings.Packets ?? MachineWidth : PacketWidth.None;
        if (width == PacketWidth.None)
        {
            for (int i = 0; i < starts.Length; i++)
            {
                results[i] = Trace(starts[i], bounds, settings);
            }

            return;
        }

        TracePackets(starts, bounds, settings, results, width);
    }

    /// <summary>The packet path itself, in the width given (where the machine lacks it, slowly, in software; tests use this).</summary>
    /// <param name="starts">The rays.</param>
    /// <param name="bounds">What ends them.</param>
    /// <param name="settings">Tolerance and budget.</param>
    /// <param name="results">One result per ray.</param>
    /// <param name="width">The registers: any width but <see cref="PacketWidth.None"/>.</param>
    internal static void TracePackets(ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings, Span<RayResult> results, PacketWidth width)
    {
        switch (width)
        {
            case PacketWidth.Two512:
                new PacketTracer<Lanes512>().Run(starts, bounds, settings, results);
                break;
            case PacketWidth.Four256:
                new PacketTracer<Lanes256>().Run(starts, bounds, settings, results);
                break;
            case PacketWidth.Eight128:
                new PacketTracer<Lanes128>().Run(starts, bounds, settings, results);
                break;
            default:
                throw new ArgumentOutOfRangeException(nameof(width), width, "a packet width");
        }
    }
}
