using System;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Monotone piecewise-cubic Hermite interpolation through knots (x_i, y_i) with strictly increasing x, slopes by
/// Fritsch and Carlson (SIAM J. Numer. Anal. 17, 238, 1980; the three-point harmonic-mean form of Fritsch and
/// Butland): the curve passes through every knot, has a continuous first derivative, and between two knots stays
/// between their two values, so it never overshoots.
/// </summary>
/// <remarks>
/// Invariant: on [x_i, x_i+1] the value lies between y_i and y_i+1 (the slopes at a local extreme are 0, and
/// elsewhere the harmonic mean keeps them within 3 times the secants, the Fritsch-Carlson region). For a camera
/// path that matters: a distance never dips below the nearer keyframe's (so never into the horizon), and an
/// inclination never leaves the keyframes' range. Outside the knots the ends are held.
/// </remarks>
public sealed class MonotoneCubic
{
    private readonly double[] _x;
    private readonly double[] _y;
    private readonly double[] _slope;

    /// <summary>Builds the interpolant.</summary>
    /// <param name="x">Strictly increasing finite abscissae (at least one).</param>
    /// <param name="y">Finite values, one per abscissa.</param>
    public MonotoneCubic(ReadOnlySpan<double> x, ReadOnlySpan<double> y)
    {
        if (x.Length == 0 || x.Length != y.Length)
        {
            throw new ArgumentException("need one value per abscissa, and at least one", nameof(y));
        }

        for (int i = 0; i < x.Length; i++)
        {
            if (!double.IsFinite(x[i]) || !double.IsFinite(y[i]) || (i > 0 && !(x[i] > x[i - 1])))
            {
                throw new ArgumentException("abscissae must be finite and strictly increasing, values finite", nameof(x));
            }
        }

        _x = x.ToArray();
        _y = y.ToArray();
        _slope = new double[x.Length];
        int n = x.Length;
        if (n == 1)
        {
            return;
        }

        double[] secant = new double[n - 1];
        for (int i = 0; i < n - 1; i++)
        {
            secant[i] = (_y[i + 1] - _y[i]) / (_x[i + 1] - _x[i]);
        }

        for (int i = 1; i < n - 1; i++)
        {
            double d0 = secant[i - 1], d1 = secant[i];
            if (d0 * d1 <= 0)
            {
                _slope[i] = 0;
                continue;
            }

            // Weighted harmonic mean (Fritsch-Butland): within the monotone region for any knot spacing.
            double h0 = _x[i] - _x[i - 1], h1 = _x[i + 1] - _x[i];
            double w0 = (2 * h1) + h0, w1 = h1 + (2 * h0);
            _slope[i] = (w0 + w1) / ((w0 / d0) + (w1 / d1));
        }

        _slope[0] = EndSlope(_x[1] - _x[0], _x.Length > 2 ? _x[2] - _x[1] : 0, secant[0], n > 2 ? secant[1] : secant[0]);
        _slope[n - 1] = EndSlope(_x[n - 1] - _x[n - 2], n > 2 ? _x[n - 2] - _x[n - 3] : 0, secant[n - 2], n > 2 ? secant[n - 3] : secant[n - 2]);
    }

    /// <summary>The value at <paramref name="x"/> (the first or last value outside the knots).</summary>
    /// <param name="x">The abscissa.</param>
    /// <returns>The value.</returns>
    public double Evaluate(double x)
    {
        int n = _x.Length;
        if (!(x > _x[0]))
        {
            return _y[0];
        }

        if (x >= _x[n - 1])
        {
            return _y[n - 1];
        }

        int i = Array.BinarySearch(_x, x);
        if (i >= 0)
        {
            return _y[i];
        }

        i = ~i - 1;
        double h = _x[i + 1] - _x[i];
        double t = (x - _x[i]) / h;
        double t2 = t * t, t3 = t2 * t;
        double h00 = (2 * t3) - (3 * t2) + 1, h10 = t3 - (2 * t2) + t, h01 = (-2 * t3) + (3 * t2), h11 = t3 - t2;
        return (h00 * _y[i]) + (h10 * h * _slope[i]) + (h01 * _y[i + 1]) + (h11 * h * _slope[i + 1]);
    }

    /// <summary>The one-sided three-point end slope, limited so the end interval stays monotone.</summary>
    private static double EndSlope(double h0, double h1, double d0, double d1)
    {
        if (h1 == 0)
        {
            return d0;
        }

        double slope = (((2 * h0) + h1) * d0 - (h0 * d1)) / (h0 + h1);
        if (slope * d0 <= 0)
        {
            return 0;
        }

        if (d0 * d1 <= 0 && Math.Abs(slope) > Math.Abs(3 * d0))
        {
            return 3 * d0;
        }

        return slope;
    }
}
