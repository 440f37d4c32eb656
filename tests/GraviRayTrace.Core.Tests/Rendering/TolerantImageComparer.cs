using System;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;

namespace GraviRayTrace.Tests.Rendering;

/// <summary>
/// Compares an image with a golden one the way ImageSharp's own tests do (TolerantImageComparer): pixels whose
/// Manhattan RGB distance is at most <c>perPixelManhattanThreshold</c> count as equal, and the summed remaining
/// difference, normalised by 255 * 3 * pixels, must stay below <c>imageThreshold</c>.
/// </summary>
internal static class TolerantImageComparer
{
    public static (double Difference, int PixelsOff, int Worst) Compare(Image<Rgb24> expected, Image<Rgb24> actual, int perPixelManhattanThreshold)
    {
        if (expected.Width != actual.Width || expected.Height != actual.Height)
        {
            throw new ArgumentException($"size {actual.Width}x{actual.Height}, golden {expected.Width}x{expected.Height}");
        }

        long total = 0;
        int off = 0, worst = 0;
        for (int y = 0; y < expected.Height; y++)
        {
            for (int x = 0; x < expected.Width; x++)
            {
                Rgb24 e = expected[x, y], a = actual[x, y];
                int d = Math.Abs(e.R - a.R) + Math.Abs(e.G - a.G) + Math.Abs(e.B - a.B);
                worst = Math.Max(worst, d);
                if (d > perPixelManhattanThreshold)
                {
                    total += d;
                    off++;
                }
            }
        }

        return (total / (255.0 * 3 * expected.Width * expected.Height), off, worst);
    }
}
