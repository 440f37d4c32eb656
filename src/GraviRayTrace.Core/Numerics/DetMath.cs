using System;
using System.Runtime.CompilerServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Elementary functions written with IEEE-754 basic operations only, so that a ray gives the same
/// bits on every machine and operating system (System.Math defers sin, cos, pow and cbrt to the C
/// runtime, whose last bits differ between glibc, musl and the Windows CRT).
/// </summary>
/// <remarks>
/// Sine and cosine are FreeBSD's msun (fdlibm) kernels k_sin.c and k_cos.c with the medium-range
/// Cody-Waite reduction of e_rem_pio2.c: error below 1 ulp for |x| &lt; 2^19 * pi/2. Arguments beyond
/// that range, which only arise in trial stages of a step that will be rejected, give NaN, which
/// the step control treats as a rejection. Exp and Log are fdlibm's e_exp.c and e_log.c (below 1 ulp).
/// </remarks>
public static partial class DetMath
{
    private const double S1 = -1.66666666666666324348e-01;
    private const double S2 = 8.33333333332248946124e-03;
    private const double S3 = -1.98412698298579493134e-04;
    private const double S4 = 2.75573137070700676789e-06;
    private const double S5 = -2.50507602534068634195e-08;
    private const double S6 = 1.58969099521155010221e-10;

    private const double C1 = 4.16666666666666019037e-02;
    private const double C2 = -1.38888888888741095749e-03;
    private const double C3 = 2.48015872894767294178e-05;
    private const double C4 = -2.75573143513906633035e-07;
    private const double C5 = 2.08757232129817482790e-09;
    private const double C6 = -1.13596475577881948265e-11;

    private const double InvPio2 = 6.36619772367581382433e-01;
    private const double Pio2A = 1.57079632673412561417e+00;
    private const double Pio2AT = 6.07710050650619224932e-11;
    private const double Pio2B = 6.07710050630396597660e-11;
    private const double Pio2BT = 2.02226624879595063154e-21;
    private const double Pio2C = 2.02226624871116645580e-21;
    private const double Pio2CT = 8.47842766036889956997e-32;

    private const double PiOver4 = 0.78539816339744830962;

    // InverseFifthRootFixed: 2^(r/5) for r = 1 to 4, and the quadratic start for m^(-1/5) on [1, 2).
    private const double FifthRoot2 = 1.148698354997035;
    private const double FifthRoot4 = 1.3195079107728942;
    private const double FifthRoot8 = 1.515716566510398;
    private const double FifthRoot16 = 1.7411011265922482;
    private const double Start0 = 1.2301105831983994;
    private const double Start1 = -0.28294463454295665;
    private const double Start2 = 0.05173968004345042;
    private const double MaxReducible = 823549.6654; // 2^19 * pi/2

    /// <summary>Sine and cosine of <paramref name="x"/> (radians) in one call.</summary>
    /// <param name="x">The angle.</param>
    /// <returns>(sin x, cos x).</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static (double Sin, double Cos) SinCos(double x)
    {
        double ax = Math.Abs(x);
        if (ax <= PiOver4)
        {
            if (ax < 7.450580596923828e-9)
            {
                // |x| < 2^-27: sin x = x and cos x = 1 to the last bit.
                return (x, 1.0);
            }

            // The reduced side's kernels with n = 0 and no tail (y0 = x, y1 = 0 exactly): so the packet form needs only
            // that side, whatever side of pi/4 its lanes lie on.
            return (KernelSin(x, 0), KernelCos(x, 0));
        }

        if (!(ax < MaxReducible))
        {
            return (double.NaN, double.NaN);
        }

        int n = Reduce(x, out double y0, out double y1);
        double s = KernelSin(y0, y1);
        double c = KernelCos(y0, y1);
        return (n & 3) switch
        {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
    }

    /// <summary>
    /// sin(pi x) and cos(pi x), exact at multiples of 1/2 (so 0, 90 and 180 degrees give exact 0 and 1).
    /// </summary>
    /// <param name="x">The angle in half-turns.</param>
    /// <returns>(sin pi x, cos pi x).</returns>
    public static (double Sin, double Cos) SinCosPi(double x)
    {
        if (!double.IsFinite(x))
        {
            return (double.NaN, double.NaN);
        }

        // x = 2k + q/2 + r with |r| <= 1/4; every operation here is exact in binary floating point.
        double reduced = x - (2.0 * Math.Round(x * 0.5, MidpointRounding.ToEven));
        double quarter = Math.Round(reduced * 2.0, MidpointRounding.ToEven);
        double r = reduced - (quarter * 0.5);
        (double s, double c) = r == 0 ? (0.0, 1.0) : SinCos(r * Math.PI);
        return ((int)quarter & 3) switch
        {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
    }

    private const double Ln2Hi = 6.93147180369123816490e-01;
    private const double Ln2Lo = 1.90821492927058770002e-10;
    private const double InvLn2 = 1.44269504088896338700e+00;
    private const double P1 = 1.66666666666666019037e-01;
    private const double P2 = -2.77777777770155933842e-03;
    private const double P3 = 6.61375632143793436117e-05;
    private const double P4 = -1.65339022054652515390e-06;
    private const double P5 = 4.13813679705723846039e-08;
    private const double Lg1 = 6.666666666666735130e-01;
    private const double Lg2 = 3.999999999940941908e-01;
    private const double Lg3 = 2.857142874366239149e-01;
    private const double Lg4 = 2.222219843214978396e-01;
    private const double Lg5 = 1.818357216161805012e-01;
    private const double Lg6 = 1.531383769920937332e-01;
    private const double Lg7 = 1.479819860511658591e-01;

    /// <summary>e^x (fdlibm e_exp.c).</summary>
    /// <param name="x">The exponent.</param>
    /// <returns>e^x.</returns>
    public static double Exp(double x)
    {
        if (double.IsNaN(x))
        {
            return x;
        }

        if (x > 7.09782712893383973096e+02)
        {
            return double.PositiveInfinity;
        }

        if (x < -7.45133219101941108420e+02)
        {
            return 0;
        }

        double hi = 0, lo = 0;
        int k = 0;
        double ax = Math.Abs(x);
        if (ax > 0.5 * 0.6931471805599453)
        {
            // x = k ln2 + r with |r| <= ln2/2, r kept as hi - lo.
            k = ax < 1.5 * 0.6931471805599453 ? (x < 0 ? -1 : 1) : (int)Math.Round(x * InvLn2, MidpointRounding.ToEven);
            hi = x - (k * Ln2Hi);
            lo = k * Ln2Lo;
            x = hi - lo;
        }
        else if (ax < 3.725290298461914e-9)
        {
            return 1 + x;
        }

        double t = x * x;
        double c = x - (t * (P1 + (t * (P2 + (t * (P3 + (t * (P4 + (t * P5)))))))));
        if (k == 0)
        {
            return 1 - (((x * c) / (c - 2.0)) - x);
        }

        double y = 1 - ((lo - ((x * c) / (2.0 - c))) - hi);
        return Math.ScaleB(y, k);
    }

    /// <summary>The natural logarithm (fdlibm e_log.c).</summary>
    /// <param name="x">A number.</param>
    /// <returns>ln x (NaN below 0, -infinity at 0).</returns>
    public static double Log(double x)
    {
        if (double.IsNaN(x) || x < 0)
        {
            return double.NaN;
        }

        if (x == 0)
        {
            return double.NegativeInfinity;
        }

        if (double.IsPositiveInfinity(x))
        {
            return x;
        }

        int k = 0;
        long bits = BitConverter.DoubleToInt64Bits(x);
        int hx = (int)(bits >> 32);
        if (hx < 0x00100000)
        {
            // Subnormal: scale up by 2^54.
            k -= 54;
            x *= 1.80143985094819840000e+16;
            bits = BitConverter.DoubleToInt64Bits(x);
            hx = (int)(bits >> 32);
        }

        k += (hx >> 20) - 1023;
        hx &= 0x000fffff;
        int i = (hx + 0x95f64) & 0x100000;

        // Normalise x or x/2 into [sqrt(2)/2, sqrt(2)).
        long low = bits & 0xffffffffL;
        x = BitConverter.Int64BitsToDouble(((long)(hx | (i ^ 0x3ff00000)) << 32) | low);
        k += i >> 20;
        double f = x - 1.0;
        double dk = k;
        if ((0x000fffff & (2 + hx)) < 3)
        {
            if (f == 0)
            {
                return (dk * Ln2Hi) + (dk * Ln2Lo);
            }

            double rr = f * f * (0.5 - (0.33333333333333333 * f));
            return k == 0 ? f - rr : (dk * Ln2Hi) - ((rr - (dk * Ln2Lo)) - f);
        }

        double s = f / (2.0 + f);
        double z = s * s;
        int ii = hx - 0x6147a;
        double w = z * z;
        int j = 0x6b851 - hx;
        double t1 = w * (Lg2 + (w * (Lg4 + (w * Lg6))));
        double t2 = z * (Lg1 + (w * (Lg3 + (w * (Lg5 + (w * Lg7))))));
        ii |= j;
        double r = t2 + t1;
        if (ii > 0)
        {
            double hfsq = 0.5 * f * f;
            return k == 0 ? f - (hfsq - (s * (hfsq + r))) : (dk * Ln2Hi) - ((hfsq - ((s * (hfsq + r)) + (dk * Ln2Lo))) - f);
        }

        return k == 0 ? f - (s * (f - r)) : (dk * Ln2Hi) - (((s * (f - r)) - (dk * Ln2Lo)) - f);
    }

    /// <summary>x^y for x &gt; 0 as exp(y ln x): a few ulps, the same bits everywhere.</summary>
    /// <param name="x">A positive base.</param>
    /// <param name="y">The exponent.</param>
    /// <returns>x^y.</returns>
    public static double Pow(double x, double y) => x == 0 ? (y > 0 ? 0 : double.PositiveInfinity) : Exp(y * Log(x));

    /// <summary>
    /// x^(-1/5) for any x &gt; 0, by Newton's method to its fixed point: for arguments outside the range of
    /// <see cref="InverseFifthRootFixed(double)"/>, which the step control takes.
    /// </summary>
    /// <param name="x">A positive finite number.</param>
    /// <returns>x^(-0.2).</returns>
    public static double InverseFifthRoot(double x) => 1.0 / Root(x, 5);

    /// <summary>
    /// x^(-1/5) within 1.25 ulps for x from 2^-1000 to 2^1000, by a fixed sequence of basic operations with no
    /// division: the step-size controller's root, taken at most once a step.
    /// </summary>
    /// <remarks>
    /// <para>
    /// With x = m 2^e (m in [1, 2)) and -e = 5q + r (r from 0 to 4), x^(-1/5) = 2^q 2^(r/5) m^(-1/5). The start is
    /// 2^q 2^(r/5) p(m), p the quadratic through m^(-1/5) at the three Chebyshev nodes of [1, 2] (relative error below
    /// 1.1e-3). Three Newton steps for z^-5 = x, z &lt;- z + (z / 5)(1 - x z^5), take the error from d to about 3 d^2
    /// each: 3.6e-6, 4e-11, then the last step's roundings (a test measures the error exactly on the range).
    /// </para>
    /// <para>
    /// It replaced the Newton iteration of <see cref="InverseFifthRoot"/> run to its fixed point in the step control:
    /// that loop took six to nine steps, each with a division, and a packet waited for its slowest lane. The packet's
    /// form, <see cref="InverseFifthRootFixed{TLanes}(TLanes)"/>, is the same operations in the same order.
    /// </para>
    /// </remarks>
    /// <param name="x">A number from <see cref="FixedRootLeast"/> to <see cref="FixedRootMost"/>.</param>
    /// <returns>x^(-0.2).</returns>
    public static double InverseFifthRootFixed(double x)
    {
        double negE = -(double)Math.ILogB(x);
        double q = Math.Floor(negE * 0.2);
        double r = negE - (5 * q);
        double m = Math.ScaleB(x, (int)negE);
        double scale = Math.ScaleB(1.0, (int)q) * (r == 1 ? FifthRoot2 : r == 2 ? FifthRoot4 : r == 3 ? FifthRoot8 : r == 4 ? FifthRoot16 : 1.0);
        double z = scale * (Start0 + (m * (Start1 + (m * Start2))));
        for (int i = 0; i < 3; i++)
        {
            double z2 = z * z;
            z += (z * 0.2) * (1 - (x * ((z2 * z2) * z)));
        }

        return z;
    }

    /// <summary>The least argument of <see cref="InverseFifthRootFixed(double)"/>, 2^-1000.</summary>
    public const double FixedRootLeast = 9.332636185032189e-302;

    /// <summary>The largest argument of <see cref="InverseFifthRootFixed(double)"/>, 2^1000.</summary>
    public const double FixedRootMost = 1.0715086071862673e301;

    /// <summary>The real cube root.</summary>
    /// <param name="x">Any finite number.</param>
    /// <returns>x^(1/3) with the sign of x.</returns>
    public static double Cbrt(double x) => x < 0 ? -Root(-x, 3) : Root(x, 3);

    /// <summary>x^(1/n) for x &gt;= 0 and n in {3, 5}: exponent-split start, then Newton steps.</summary>
    private static double Root(double x, int n)
    {
        if (x == 0 || !double.IsFinite(x))
        {
            return x;
        }

        // Start within a factor 2 from the binary exponent, then Newton y <- y - (y^n - x) / (n y^(n-1)), at most 60
        // steps, until a step changes nothing.
        int e = Math.ILogB(x);
        double y = Math.ScaleB(1.0, e / n);
        double previous = double.NaN;
        for (int i = 0; i < 60; i++)
        {
            double yn1 = n == 3 ? y * y : y * y * y * y;
            double next = y - (((yn1 * y) - x) / (n * yn1));
            if (next == y)
            {
                break;
            }

            if (next == previous)
            {
                // Rounding has the iteration alternate between two neighbours (for about 8 % of fifth roots): it
                // would run to the 60th step. That step's value, known now by the parity, ends it early.
                return (61 - i) % 2 == 0 ? previous : y;
            }

            previous = y;
            y = next;
        }

        return y;
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static double KernelSin(double x, double y)
    {
        double z = x * x;
        double v = z * x;
        double r = S2 + (z * (S3 + (z * (S4 + (z * (S5 + (z * S6)))))));
        return x - (((z * ((0.5 * y) - (v * r))) - y) - (v * S1));
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static double KernelCos(double x, double y)
    {
        double z = x * x;
        double w = z * z;
        double r = (z * (C1 + (z * (C2 + (z * C3))))) + (w * w * (C4 + (z * (C5 + (z * C6)))));
        double hz = 0.5 * z;
        w = 1.0 - hz;
        return w + (((1.0 - w) - hz) + ((z * r) - (x * y)));
    }

    /// <summary>x = n pi/2 + (y0 + y1) with |y0 + y1| &lt;= pi/4 (e_rem_pio2.c, medium case).</summary>
    /// <remarks>Inlined into the sine: the right-hand side takes it on most evaluations, and a call there cost one ray at a time a few per cent.</remarks>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static int Reduce(double x, out double y0, out double y1)
    {
        double fn = Math.Round(x * InvPio2, MidpointRounding.ToEven);
        int n = (int)fn;
        double r = x - (fn * Pio2A);
        double w = fn * Pio2AT;
        y0 = r - w;
        int j = Exponent(x);
        if (j - Exponent(y0) > 16)
        {
            // Cancellation: use the second 33 bits of pi/2.
            double t = r;
            w = fn * Pio2B;
            r = t - w;
            w = (fn * Pio2BT) - ((t - r) - w);
            y0 = r - w;
            if (j - Exponent(y0) > 49)
            {
                t = r;
                w = fn * Pio2C;
                r = t - w;
                w = (fn * Pio2CT) - ((t - r) - w);
                y0 = r - w;
            }
        }

        y1 = (r - y0) - w;
        return n;
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static int Exponent(double x) => (int)((BitConverter.DoubleToInt64Bits(x) >> 52) & 0x7ff);
}
