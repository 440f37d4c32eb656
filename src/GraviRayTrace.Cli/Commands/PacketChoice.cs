using System.CommandLine;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// The <c>--packets</c> option of the commands that compare speeds (<c>bench film</c>, <c>trace</c>): which registers
/// rays are traced in, passed on in the settings (<see cref="TraceSettings.Packets"/>). The results are the same bits
/// whatever it says.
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

    /// <summary>The width an option value names.</summary>
    /// <param name="choice">The option's value.</param>
    /// <returns>The width; null for the machine's.</returns>
    public static PacketWidth? Parse(string choice) => choice switch
    {
        "512" => PacketWidth.Two512,
        "256" => PacketWidth.Four256,
        "128" => PacketWidth.Eight128,
        "off" => PacketWidth.None,
        _ => null,
    };

    /// <summary>What rays are traced in, for reports.</summary>
    /// <param name="width">The width (null: the machine's).</param>
    /// <returns>A phrase.</returns>
    public static string Describe(PacketWidth? width) =>
        width == PacketWidth.None ? "off: one ray at a time (--packets off)" : RayTracer.PacketDescription(width ?? RayTracer.MachineWidth);
}
