using System;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Rendering;

/// <summary>
/// The sRGB transfer function (IEC 61966-2-1) both ways, by tables built with deterministic arithmetic so
/// that the same linear image gives the same bytes on every machine.
/// </summary>
public static class Srgb
{
    private const int EncodeSize = 1 << 14;
    private static readonly double[] s_decode = BuildDecode();
    private static readonly byte[] s_encode = BuildEncode();

    /// <summary>Linear value of an 8-bit sRGB code.</summary>
    /// <param name="code">0 to 255.</param>
    /// <returns>Linear light in [0, 1].</returns>
    public static double ToLinear(byte code) => s_decode[code];

    /// <summary>8-bit sRGB code of a linear value, clamped to [0, 1], rounded to the nearest of 16384 steps.</summary>
    /// <param name="linear">Linear light.</param>
    /// <returns>The code.</returns>
    public static byte ToCode(double linear)
    {
        if (!(linear > 0))
        {
            return 0;
        }

        return linear >= 1 ? (byte)255 : s_encode[(int)((linear * (EncodeSize - 1)) + 0.5)];
    }

    private static double Decode(double v) => v <= 0.04045 ? v / 12.92 : DetMath.Pow((v + 0.055) / 1.055, 2.4);

    private static double Encode(double l) => l <= 0.0031308 ? 12.92 * l : (1.055 * DetMath.Pow(l, 1 / 2.4)) - 0.055;

    private static double[] BuildDecode()
    {
        double[] table = new double[256];
        for (int i = 0; i < 256; i++)
        {
            table[i] = Decode(i / 255.0);
        }

        return table;
    }

    private static byte[] BuildEncode()
    {
        byte[] table = new byte[EncodeSize];
        for (int i = 0; i < EncodeSize; i++)
        {
            table[i] = (byte)Math.Clamp((int)((Encode(i / (double)(EncodeSize - 1)) * 255) + 0.5), 0, 255);
        }

        return table;
    }
}
