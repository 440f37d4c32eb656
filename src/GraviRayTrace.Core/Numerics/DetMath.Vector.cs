using System.Runtime.CompilerServices;
using System.Runtime.Intrinsics;

namespace GraviRayTrace.Numerics;

/// <summary>The packet form of <see cref="DetMath.SinCos(double)"/>: every lane gets the scalar function's bits.</summary>
/// <remarks>
/// The same operations in the same order on each lane (IEEE addition, multiplication and division round the same
/// in a vector register as in a scalar one, and no multiply-add is fused on either path); the scalar branches
/// become selections between both sides, each computed for every lane. A test compares the bits on every
/// range the scalar code distinguishes.
/// </remarks>
public static partial class DetMath
{
    /// <summary>Sine and cosine of each lane, bit for bit <see cref="SinCos(double)"/>.</summary>
    /// <param name="x">Radians.</param>
    /// <returns>(sin, cos) per lane.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static (Vector512<double> Sin, Vector512<double> Cos) SinCos(Vector512<double> x)
    {
        Vector512<double> ax = Vector512.Abs(x);
        Vector512<double> tiny = Vector512.LessThan(ax, Vector512.Create(7.450580596923828e-9));
        Vector512<double> small = Vector512.LessThanOrEqual(ax, Vector512.Create(PiOver4));
        Vector512<double> reducible = Vector512.LessThan(ax, Vector512.Create(MaxReducible));

        // |x| <= pi/4: the kernels without a tail.
        Vector512<double> sSmall = KernelSin(x);
        Vector512<double> cSmall = KernelCos(x, Vector512<double>.Zero);

        // Otherwise x = n pi/2 + (y0 + y1), then the kernels and the quadrant's swap.
        Vector512<double> fn = Vector512.Round(x * Vector512.Create(InvPio2));
        (Vector512<double> y0, Vector512<double> y1) = Reduce(x, fn);
        Vector512<double> s = KernelSin(y0, y1);
        Vector512<double> c = KernelCos(y0, y1);
        Vector512<long> quadrant = Vector512.ConvertToInt64(fn) & Vector512.Create(3L);
        Vector512<double> q1 = Vector512.Equals(quadrant, Vector512.Create(1L)).AsDouble();
        Vector512<double> q2 = Vector512.Equals(quadrant, Vector512.Create(2L)).AsDouble();
        Vector512<double> q3 = Vector512.Equals(quadrant, Vector512.Create(3L)).AsDouble();
        Vector512<double> sinReduced = Vector512.ConditionalSelect(q1, c, Vector512.ConditionalSelect(q2, -s, Vector512.ConditionalSelect(q3, -c, s)));
        Vector512<double> cosReduced = Vector512.ConditionalSelect(q1, -s, Vector512.ConditionalSelect(q2, -c, Vector512.ConditionalSelect(q3, s, c)));

        Vector512<double> nan = Vector512.Create(double.NaN);
        Vector512<double> sin = Vector512.ConditionalSelect(reducible, sinReduced, nan);
        Vector512<double> cos = Vector512.ConditionalSelect(reducible, cosReduced, nan);
        sin = Vector512.ConditionalSelect(small, Vector512.ConditionalSelect(tiny, x, sSmall), sin);
        cos = Vector512.ConditionalSelect(small, Vector512.ConditionalSelect(tiny, Vector512<double>.One, cSmall), cos);
        return (sin, cos);
    }

    /// <summary>
    /// x^(-1/5) per lane, bit for bit <see cref="InverseFifthRoot(double)"/> for lanes that are zero, infinite, NaN or
    /// normal; a subnormal lane is flagged in <paramref name="scalar"/> (all bits set) and must be taken from the
    /// scalar function (its binary exponent is not in its exponent bits).
    /// </summary>
    /// <param name="x">The values.</param>
    /// <param name="scalar">Set where a lane needs the scalar function.</param>
    /// <returns>1 / x^(1/5) per lane.</returns>
    public static Vector512<double> InverseFifthRoot(Vector512<double> x, out Vector512<double> scalar)
    {
        // Root(x, 5): x itself for 0, infinities and NaN; else Newton from 2^(ilogb(x) / 5) until a step changes
        // nothing (each lane stops where the scalar loop breaks: once next == y, y stays), at most 60 steps.
        Vector512<double> special = Vector512.Equals(x, Vector512<double>.Zero) | ~Vector512.LessThan(Vector512.Abs(x), Vector512.Create(double.PositiveInfinity));
        Vector512<long> bits = Vector512.ShiftRightLogical(x.AsInt64(), 52) & Vector512.Create(0x7ffL);
        scalar = Vector512.Equals(bits, Vector512<long>.Zero).AsDouble() & ~special;
        Vector512<long> e = bits - Vector512.Create(1023L);

        // C# integer division truncates toward zero, as the conversion does; e / 5 is exact or far from a whole number.
        Vector512<long> k = Vector512.ConvertToInt64(Vector512.ConvertToDouble(e) / Vector512.Create(5.0));
        Vector512<double> y = Vector512.ShiftLeft(k + Vector512.Create(1023L), 52).AsDouble();
        Vector512<double> done = special | scalar;
        Vector512<double> five = Vector512.Create(5.0);
        for (int i = 0; i < 60 && !Vector512.EqualsAll(done.AsInt64(), Vector512<long>.AllBitsSet); i++)
        {
            Vector512<double> yn1 = ((y * y) * y) * y;
            Vector512<double> next = y - (((yn1 * y) - x) / (five * yn1));
            done |= Vector512.Equals(next, y);
            y = Vector512.ConditionalSelect(done, y, next);
        }

        return Vector512<double>.One / Vector512.ConditionalSelect(special, x, y);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> KernelSin(Vector512<double> x)
    {
        Vector512<double> z = x * x;
        Vector512<double> v = z * x;
        Vector512<double> r = Vector512.Create(S2) + (z * (Vector512.Create(S3) + (z * (Vector512.Create(S4) + (z * (Vector512.Create(S5) + (z * Vector512.Create(S6))))))));
        return x + (v * (Vector512.Create(S1) + (z * r)));
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> KernelSin(Vector512<double> x, Vector512<double> y)
    {
        Vector512<double> z = x * x;
        Vector512<double> v = z * x;
        Vector512<double> r = Vector512.Create(S2) + (z * (Vector512.Create(S3) + (z * (Vector512.Create(S4) + (z * (Vector512.Create(S5) + (z * Vector512.Create(S6))))))));
        return x - (((z * ((Vector512.Create(0.5) * y) - (v * r))) - y) - (v * Vector512.Create(S1)));
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> KernelCos(Vector512<double> x, Vector512<double> y)
    {
        Vector512<double> z = x * x;
        Vector512<double> w = z * z;
        Vector512<double> r = (z * (Vector512.Create(C1) + (z * (Vector512.Create(C2) + (z * Vector512.Create(C3)))))) + (w * w * (Vector512.Create(C4) + (z * (Vector512.Create(C5) + (z * Vector512.Create(C6))))));
        Vector512<double> hz = Vector512.Create(0.5) * z;
        w = Vector512<double>.One - hz;
        return w + (((Vector512<double>.One - w) - hz) + ((z * r) - (x * y)));
    }

    /// <summary>The scalar Reduce's three refinements, each lane taking the one its cancellation calls for.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static (Vector512<double> Y0, Vector512<double> Y1) Reduce(Vector512<double> x, Vector512<double> fn)
    {
        Vector512<double> r = x - (fn * Vector512.Create(Pio2A));
        Vector512<double> w = fn * Vector512.Create(Pio2AT);
        Vector512<double> y0 = r - w;
        Vector512<long> j = Exponent(x);

        Vector512<double> t = r;
        Vector512<double> w2 = fn * Vector512.Create(Pio2B);
        Vector512<double> r2 = t - w2;
        w2 = (fn * Vector512.Create(Pio2BT)) - ((t - r2) - w2);
        Vector512<double> y02 = r2 - w2;

        t = r2;
        Vector512<double> w3 = fn * Vector512.Create(Pio2C);
        Vector512<double> r3 = t - w3;
        w3 = (fn * Vector512.Create(Pio2CT)) - ((t - r3) - w3);
        Vector512<double> y03 = r3 - w3;

        Vector512<double> second = Vector512.GreaterThan(j - Exponent(y0), Vector512.Create(16L)).AsDouble();
        Vector512<double> third = second & Vector512.GreaterThan(j - Exponent(y02), Vector512.Create(49L)).AsDouble();
        r = Vector512.ConditionalSelect(third, r3, Vector512.ConditionalSelect(second, r2, r));
        w = Vector512.ConditionalSelect(third, w3, Vector512.ConditionalSelect(second, w2, w));
        y0 = Vector512.ConditionalSelect(third, y03, Vector512.ConditionalSelect(second, y02, y0));
        return (y0, (r - y0) - w);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<long> Exponent(Vector512<double> x) => Vector512.ShiftRightLogical(x.AsInt64(), 52) & Vector512.Create(0x7ffL);
}
