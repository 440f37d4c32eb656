using System;
using System.Numerics;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace GraviRayTrace.Rendering;

/// <summary>A linear-light RGB colour (sRGB primaries), components usually in [0, 1].</summary>
/// <param name="R">Red.</param>
/// <param name="G">Green.</param>
/// <param name="B">Blue.</param>
public readonly record struct Rgb(double R, double G, double B)
{
    /// <summary>Gets black.</summary>
    public static Rgb Black => default;

    /// <summary>The documented colour of a pixel whose ray could not be determined (magenta).</summary>
    public static Rgb Undetermined => new(1, 0, 1);

    /// <summary>Adds two colours.</summary>
    /// <param name="x">One.</param>
    /// <param name="y">The other.</param>
    /// <returns>The sum.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Rgb operator +(Rgb x, Rgb y) => new(x.R + y.R, x.G + y.G, x.B + y.B);

    /// <summary>Scales a colour.</summary>
    /// <param name="x">The colour.</param>
    /// <param name="k">The factor.</param>
    /// <returns>The product.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Rgb operator *(Rgb x, double k) => new(x.R * k, x.G * k, x.B * k);

    /// <summary>Multiplies channel by channel.</summary>
    /// <param name="x">One.</param>
    /// <param name="y">The other.</param>
    /// <returns>The product.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Rgb operator *(Rgb x, Rgb y) => new(x.R * y.R, x.G * y.G, x.B * y.B);

    /// <summary>Adds two colours.</summary>
    /// <param name="x">One.</param>
    /// <param name="y">The other.</param>
    /// <returns>The sum.</returns>
    public static Rgb Add(Rgb x, Rgb y) => x + y;

    /// <summary>Scales a colour.</summary>
    /// <param name="x">The colour.</param>
    /// <param name="k">The factor.</param>
    /// <returns>The product.</returns>
    public static Rgb Multiply(Rgb x, double k) => x * k;

    /// <summary>Multiplies channel by channel.</summary>
    /// <param name="x">One.</param>
    /// <param name="y">The other.</param>
    /// <returns>The product.</returns>
    public static Rgb Multiply(Rgb x, Rgb y) => x * y;

    /// <summary>The largest channel difference in linear light.</summary>
    /// <param name="other">The other colour.</param>
    /// <returns>max(|dR|, |dG|, |dB|).</returns>
    public double MaxDifference(Rgb other) => Math.Max(Math.Abs(R - other.R), Math.Max(Math.Abs(G - other.G), Math.Abs(B - other.B)));

    /// <summary>
    /// The quality modes' measure of "differs": the largest channel difference of sqrt(linear), close to sRGB's
    /// perceptual steps, so that edges between dim colours (faint stars, the disc's cool rim) count as much as bright ones.
    /// </summary>
    /// <param name="other">The other colour.</param>
    /// <returns>max over channels of |sqrt(c1) - sqrt(c2)| (negative channels count as 0).</returns>
    public double PerceptualDifference(Rgb other) => Math.Max(
        Math.Abs(Root(R) - Root(other.R)),
        Math.Max(Math.Abs(Root(G) - Root(other.G)), Math.Abs(Root(B) - Root(other.B))));

    /// <summary>
    /// The channels' roots as <see cref="PerceptualDifference"/> takes them: a.PerceptualDifference(b) is
    /// a.Roots().MaxDifference(b.Roots()), bit for bit, for a pass that compares each colour with several others
    /// (a method, not a property: a record's ToString prints its properties, and this one is an Rgb too).
    /// </summary>
    /// <returns>(sqrt R, sqrt G, sqrt B), negative channels as 0.</returns>
    public Rgb Roots() => new(Root(R), Root(G), Root(B));

    /// <summary>
    /// <see cref="Roots()"/> of every colour of a span, in vectors where the machine has them: a square root is
    /// correctly rounded in a vector as in a scalar, so each is <see cref="Roots()"/>'s, bit for bit.
    /// </summary>
    /// <param name="colours">The colours.</param>
    /// <param name="roots">Their roots, as long as <paramref name="colours"/>.</param>
    public static void Roots(ReadOnlySpan<Rgb> colours, Span<Rgb> roots)
    {
        if (roots.Length != colours.Length)
        {
            throw new ArgumentException("needs one root per colour", nameof(roots));
        }

        // A colour is three doubles in a row, so the channels of a span are one span of doubles.
        ReadOnlySpan<double> channels = MemoryMarshal.Cast<Rgb, double>(colours);
        Span<double> rooted = MemoryMarshal.Cast<Rgb, double>(roots);
        int i = 0;
        if (Vector.IsHardwareAccelerated)
        {
            for (; i <= channels.Length - Vector<double>.Count; i += Vector<double>.Count)
            {
                var c = new Vector<double>(channels[i..]);
                Vector.ConditionalSelect(Vector.GreaterThan(c, Vector<double>.Zero), Vector.SquareRoot(c), Vector<double>.Zero).CopyTo(rooted[i..]);
            }
        }

        for (; i < channels.Length; i++)
        {
            rooted[i] = Root(channels[i]);
        }
    }

    private static double Root(double c) => c > 0 ? Math.Sqrt(c) : 0;

    /// <summary>Gets a value indicating whether every channel is a finite number.</summary>
    public bool IsFinite => double.IsFinite(R) && double.IsFinite(G) && double.IsFinite(B);
}
