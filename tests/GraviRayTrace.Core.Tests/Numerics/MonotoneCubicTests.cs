using System;
using GraviRayTrace.Numerics;
using Xunit;

namespace GraviRayTrace.Tests.Numerics;

public class MonotoneCubicTests
{
    [Fact]
    public void PassesThroughEveryKnotAndHoldsTheEnds()
    {
        double[] x = [0, 1, 3, 4.5, 10];
        double[] y = [5, -2, 7, 7, 100];
        var curve = new MonotoneCubic(x, y);
        for (int i = 0; i < x.Length; i++)
        {
            Assert.Equal(y[i], curve.Evaluate(x[i]));
        }

        Assert.Equal(5, curve.Evaluate(-3));
        Assert.Equal(100, curve.Evaluate(11));
    }

    [Fact]
    public void NeverLeavesTheRangeOfTwoNeighbouringKnots()
    {
        // Random knots, spacing and values (seeded): between two knots the curve stays between their values.
        var random = new Random(20261216);
        for (int trial = 0; trial < 200; trial++)
        {
            int n = random.Next(2, 9);
            double[] x = new double[n], y = new double[n];
            for (int i = 0; i < n; i++)
            {
                x[i] = (i == 0 ? 0 : x[i - 1]) + 0.01 + (random.NextDouble() * (random.Next(2) == 0 ? 0.1 : 20));
                y[i] = random.Next(3) == 0 && i > 0 ? y[i - 1] : (random.NextDouble() - 0.5) * 1000;
            }

            var curve = new MonotoneCubic(x, y);
            for (int i = 0; i < n - 1; i++)
            {
                double lo = Math.Min(y[i], y[i + 1]), hi = Math.Max(y[i], y[i + 1]);
                for (int k = 1; k < 50; k++)
                {
                    double v = curve.Evaluate(x[i] + ((x[i + 1] - x[i]) * k / 50));
                    Assert.InRange(v, lo - (1e-12 * Math.Abs(hi)), hi + (1e-12 * Math.Abs(hi)));
                }
            }
        }
    }

    [Fact]
    public void HasAContinuousSlopeAtTheKnots()
    {
        double[] x = [0, 2, 3, 7];
        double[] y = [0, 1, 5, 6];
        var curve = new MonotoneCubic(x, y);
        const double h = 1e-6;
        for (int i = 1; i < x.Length - 1; i++)
        {
            double left = (curve.Evaluate(x[i]) - curve.Evaluate(x[i] - h)) / h;
            double right = (curve.Evaluate(x[i] + h) - curve.Evaluate(x[i])) / h;
            Assert.Equal(left, right, 1e-4);
        }
    }

    [Fact]
    public void TwoKnotsMakeAStraightLine()
    {
        var curve = new MonotoneCubic([0, 4], [1, 9]);
        Assert.Equal(3, curve.Evaluate(1), 1e-14);
        Assert.Equal(7, curve.Evaluate(3), 1e-14);
    }

    [Fact]
    public void RefusesKnotsThatDoNotGoForward()
    {
        Assert.Throws<ArgumentException>(() => new MonotoneCubic([0, 0], [1, 2]));
        Assert.Throws<ArgumentException>(() => new MonotoneCubic([0, double.NaN], [1, 2]));
        Assert.Throws<ArgumentException>(() => new MonotoneCubic([], []));
    }
}
