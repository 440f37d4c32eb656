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
/// the step control treats as a rejection.
/// </remarks>
public static class DetMath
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

            return (KernelSin(x, 0, false), KernelCos(x, 0));
        }

        if (!(ax < MaxReducible))
        {
            return (double.NaN, double.NaN);
        }

        int n = Reduce(x, out double y0, out double y1);
        double s = KernelSin(y0, y1, true);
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

    /// <summary>x^(-1/5) for x &gt; 0, by Newton's method (a step-size heuristic needs this often).</summary>
    /// <param name="x">A positive finite number.</param>
    /// <returns>x^(-0.2).</returns>
    public static double InverseFifthRoot(double x) => 1.0 / Root(x, 5);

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

        // Start within a factor 2 from the binary exponent, then Newton y <- y - (y^n - x) / (n y^(n-1)).
        int e = Math.ILogB(x);
        double y = Math.ScaleB(1.0, e / n);
        for (int i = 0; i < 60; i++)
        {
            double yn1 = n == 3 ? y * y : y * y * y * y;
            double next = y - (((yn1 * y) - x) / (n * yn1));
            if (next == y)
            {
                break;
            }

            y = next;
        }

        return y;
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static double KernelSin(double x, double y, bool hasTail)
    {
        double z = x * x;
        double v = z * x;
        double r = S2 + (z * (S3 + (z * (S4 + (z * (S5 + (z * S6)))))));
        if (!hasTail)
        {
            return x + (v * (S1 + (z * r)));
        }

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
