using System;
using System.Collections.Generic;
using System.Numerics;
using GraviRayTrace.Numerics;
using Xunit;

namespace GraviRayTrace.Tests.Numerics;

public class DetMathTests
{
    private static double Ulps(double x, double reference)
    {
        double ulp = Math.Max(Math.BitIncrement(Math.Abs(reference)) - Math.Abs(reference), double.Epsilon);
        return Math.Abs(x - reference) / ulp;
    }

    [Fact]
    public void SinCosAgreeWithTheRuntimeWithinOneUlp()
    {
        var random = new Random(20261213);
        for (int i = 0; i < 200_000; i++)
        {
            // Mostly the tracer's range (near [0, pi/2]), plus wide arguments for the reduction.
            double x = i % 4 == 0 ? (random.NextDouble() - 0.5) * 2e5 : (random.NextDouble() * 2.2) - 0.3;
            (double s, double c) = DetMath.SinCos(x);
            Assert.True(Ulps(s, Math.Sin(x)) <= 1 || Math.Abs(s - Math.Sin(x)) < 1e-300, $"sin({x:R}) = {s:R}, runtime {Math.Sin(x):R}");
            Assert.True(Ulps(c, Math.Cos(x)) <= 1 || Math.Abs(c - Math.Cos(x)) < 1e-300, $"cos({x:R}) = {c:R}, runtime {Math.Cos(x):R}");
        }
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(1e-20)]
    [InlineData(Math.PI / 2)]
    [InlineData(Math.PI)]
    [InlineData(-Math.PI / 4)]
    [InlineData(1e5)]
    public void SinCosAtSpecialArguments(double x)
    {
        (double s, double c) = DetMath.SinCos(x);
        Assert.True(Ulps(s, Math.Sin(x)) <= 1);
        Assert.True(Ulps(c, Math.Cos(x)) <= 1);
    }

    [Fact]
    public void SinCosOutsideTheReducibleRangeIsNaN()
    {
        Assert.True(double.IsNaN(DetMath.SinCos(1e7).Sin));
        Assert.True(double.IsNaN(DetMath.SinCos(double.PositiveInfinity).Cos));
    }

    [Theory]
    [InlineData(0.0, 0.0, 1.0)]
    [InlineData(0.5, 1.0, 0.0)]
    [InlineData(1.0, 0.0, -1.0)]
    [InlineData(1.5, -1.0, 0.0)]
    [InlineData(-0.5, -1.0, 0.0)]
    public void SinCosPiIsExactAtHalfTurns(double x, double sin, double cos)
    {
        (double s, double c) = DetMath.SinCosPi(x);
        Assert.Equal(sin, s);
        Assert.Equal(cos, c);
    }

    [Fact]
    public void SinCosPiMatchesTheRuntime()
    {
        for (double x = -3; x < 3; x += 0.0137)
        {
            (double s, double c) = DetMath.SinCosPi(x);
            // The runtime's SinCosPi reduces exactly too; both round to within an ulp or two.
            (double sinPi, double cosPi) = double.SinCosPi(x);
            Assert.Equal(sinPi, s, 4e-16);
            Assert.Equal(cosPi, c, 4e-16);
        }
    }

    [Theory]
    [InlineData(27.0)]
    [InlineData(2.0)]
    [InlineData(1e-30)]
    [InlineData(3.5e200)]
    [InlineData(-8.0)]
    public void CubeRootIsAccurate(double x)
    {
        Assert.True(Ulps(DetMath.Cbrt(x), Math.Cbrt(x)) <= 1);
    }

    [Theory]
    [InlineData(1.0)]
    [InlineData(32.0)]
    [InlineData(1e-12)]
    [InlineData(7.3e9)]
    public void InverseFifthRootIsAccurate(double x)
    {
        // A step-size factor needs a few ulps, not correct rounding: root then reciprocal, two roundings.
        Assert.True(Ulps(DetMath.InverseFifthRoot(x), Math.Pow(x, -0.2)) <= 4);
    }

    [Fact]
    public void TheFixedInverseFifthRootIsWithinAnUlpOverItsRange()
    {
        // Its claim: within 1.25 ulps of the true root for 2^-1000 to 2^1000 (the last step's roundings; 1.002 at worst
        // here), measured exactly (Math.Pow(x, -0.2) is no reference: -0.2 is not -1/5, which moves 2^200 by 35 ulps).
        // Two Newton steps instead of three err by 1e5 ulps.
        var random = new Random(5);
        Assert.Equal(DetMath.FixedRootLeast, Math.ScaleB(1, -1000));
        Assert.Equal(DetMath.FixedRootMost, Math.ScaleB(1, 1000));
        var xs = new List<double> { DetMath.FixedRootLeast, DetMath.FixedRootMost, 1, 2, 0.5, 32, 1.99999999, StepControl.FullGrowthError, StepControl.NoGrowthError };
        for (int i = 0; i < 100_000; i++)
        {
            xs.Add(i % 2 == 0
                ? StepControl.FullGrowthError + ((StepControl.NoGrowthError - StepControl.FullGrowthError) * random.NextDouble())
                : Math.ScaleB(1 + random.NextDouble(), random.Next(-1000, 1000)));
        }

        foreach (double x in xs)
        {
            double z = DetMath.InverseFifthRootFixed(x);
            Assert.True(FifthRootErrorInUlps(z, x) <= 1.25, $"{x:R}: {z:R} is {FifthRootErrorInUlps(z, x)} ulps from x^(-1/5)");
        }
    }

    /// <summary>How far z is from x^(-1/5), in ulps of z, from z^5 x - 1 computed exactly in integers.</summary>
    private static double FifthRootErrorInUlps(double z, double x)
    {
        (BigInteger mz, int ez) = Dyadic(z);
        (BigInteger mx, int ex) = Dyadic(x);
        BigInteger product = BigInteger.Pow(mz, 5) * mx;
        int e = (5 * ez) + ex;

        // z^5 x = product 2^e; with z = r (1 + d), z^5 x = 1 + 5 d to first order.
        double deviation = e >= 0
            ? (double)((product << e) - 1)
            : (double)(product - (BigInteger.One << -e)) / Math.ScaleB(1.0, -e);
        double relative = Math.Abs(deviation) / 5;
        return relative * z / (Math.BitIncrement(z) - z);
    }

    private static (BigInteger Mantissa, int Exponent) Dyadic(double x)
    {
        long bits = BitConverter.DoubleToInt64Bits(x);
        int biased = (int)((bits >> 52) & 0x7FF);
        return ((bits & 0xFFFFFFFFFFFFFL) | (1L << 52), biased - 1075);
    }

    [Fact]
    public void RootsEndedAtATwoCycleAreTheSixtyStepLoopsBitForBit()
    {
        // The roots end early where Newton alternates between two neighbours; the loop run to its 60 steps is the
        // reference. Step sequences, and so every image, depend on these bits.
        var random = new Random(60);
        int cycled = 0;
        for (int i = 0; i < 40_000; i++)
        {
            double x = Math.Pow(10, -12 + (14 * random.NextDouble()));
            (double fifth, bool fifthCycled) = FullLoopRoot(x, 5);
            (double cube, bool cubeCycled) = FullLoopRoot(x, 3);
            cycled += (fifthCycled ? 1 : 0) + (cubeCycled ? 1 : 0);
            Assert.True(BitConverter.DoubleToInt64Bits(1.0 / fifth) == BitConverter.DoubleToInt64Bits(DetMath.InverseFifthRoot(x)), $"fifth root of {x:R}");
            Assert.True(BitConverter.DoubleToInt64Bits(cube) == BitConverter.DoubleToInt64Bits(DetMath.Cbrt(x)), $"cube root of {x:R}");
        }

        Assert.True(cycled > 1000, $"only {cycled} inputs alternated");
    }

    private static (double Root, bool Cycled) FullLoopRoot(double x, int n)
    {
        double y = Math.ScaleB(1.0, Math.ILogB(x) / n);
        for (int i = 0; i < 60; i++)
        {
            double yn1 = n == 3 ? y * y : y * y * y * y;
            double next = y - (((yn1 * y) - x) / (n * yn1));
            if (next == y)
            {
                return (y, false);
            }

            y = next;
        }

        return (y, true);
    }

    [Fact]
    public void ExpAndLogAgreeWithTheRuntimeWithinOneUlp()
    {
        var random = new Random(7);
        for (int i = 0; i < 100_000; i++)
        {
            double x = (random.NextDouble() - 0.5) * 1400;
            Assert.True(Ulps(DetMath.Exp(x), Math.Exp(x)) <= 1, $"exp({x:R})");
            double y = Math.Exp((random.NextDouble() - 0.5) * 1400);
            Assert.True(Ulps(DetMath.Log(y), Math.Log(y)) <= 1, $"log({y:R})");
        }

        Assert.Equal(1.0, DetMath.Exp(0));
        Assert.Equal(0.0, DetMath.Log(1));
        Assert.Equal(Math.E, DetMath.Exp(1), 1e-15);
        Assert.True(Ulps(DetMath.Log(5e-324), Math.Log(5e-324)) <= 1);
        Assert.True(double.IsNaN(DetMath.Log(-1)));
        Assert.Equal(double.PositiveInfinity, DetMath.Exp(710));
    }

    [Fact]
    public void PowIsCloseToTheRuntime()
    {
        foreach (double x in new[] { 0.001, 0.5, 2.0, 1234.5 })
        {
            foreach (double y in new[] { -2.4, 0.25, 1 / 2.4, 3.0 })
            {
                Assert.Equal(Math.Pow(x, y), DetMath.Pow(x, y), Math.Pow(x, y) * 1e-14);
            }
        }
    }
}
