using System;
using System.CommandLine;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// The <c>--packets</c> option of the commands that compare speeds (<c>bench film</c>, <c>trace</c>): which registers
/// rays are traced in. The results are the same bits whatever it says.
/// </summary>
internal static class PacketChoice
{
    /// <summary>The option, default <c>auto</c>.</summary>
    /// <returns>A new option.</returns>
    public static Option<string> Create()
    {
        var option = new Option<string>("--packets")
        {
            Description = "auto: rays in packets in this machine's widest registers; 512, 256 or 128: that register width (emulated in software where the processor lacks it); off: one ray at a time. The results are the same; this compares speeds.",
            DefaultValueFactory = _ => "auto",
        };
        option.AcceptOnlyFromAmong("auto", "512", "256", "128", "off");
        return option;
    }

    /// <summary>Runs <paramref name="run"/> with the choice in force, and the machine's own width again after it.</summary>
    /// <typeparam name="T">What it returns.</typeparam>
    /// <param name="choice">The option's value.</param>
    /// <param name="run">The work, given whether to use packets at all and what the rays are traced in (for reports).</param>
    /// <returns>What the work returns.</returns>
    public static T Run<T>(string choice, Func<bool, string, T> run)
    {
        bool packets = choice != "off";
        RayTracer.ForcedWidth = choice switch
        {
            "512" => RayTracer.PacketWidth.Two512,
            "256" => RayTracer.PacketWidth.Four256,
            "128" => RayTracer.PacketWidth.Eight128,
            _ => null,
        };
        try
        {
            return run(packets, packets ? RayTracer.PacketDescription : "off: one ray at a time (--packets off)");
        }
        finally
        {
            RayTracer.ForcedWidth = null;
        }
    }
}
