using System;
using GraviRayTrace.Numerics;
using Xunit;

namespace GraviRayTrace.Tests.Numerics;

public class StepControlTests
{
    [Fact]
    public void GrowthSkipsTheRootOnlyWhereTheClampDecidesIt()
    {
        // Every error an accepted step can have, densest around the two bounds: the shortcut gives the clamped root's
        // bits. Bounds moved by even 1 % into the band would fail here.
        var random = new Random(188);
        for (int i = 0; i < 200_000; i++)
        {
            double err = i % 4 switch
            {
                0 => Math.Pow(10, -12 * random.NextDouble()),
                1 => StepControl.FullGrowthError * (0.95 + (0.1 * random.NextDouble())),
                2 => StepControl.NoGrowthError * (0.95 + (0.1 * random.NextDouble())),
                _ => random.NextDouble(),
            };
            // Below the root's range (2^-1000) the root is larger than any clamp.
            double root = err >= DetMath.FixedRootLeast ? DetMath.InverseFifthRootFixed(err) : double.PositiveInfinity;
            double clamped = Math.Min(StepControl.MaxGrowth, Math.Max(1.0, StepControl.Safety * root));
            Assert.True(BitConverter.DoubleToInt64Bits(clamped) == BitConverter.DoubleToInt64Bits(StepControl.Growth(err)), $"err {err:R}: {StepControl.Growth(err):R}, the clamped root {clamped:R}");
        }

        Assert.Equal(StepControl.MaxGrowth, StepControl.Growth(0));
        Assert.Equal(1.0, StepControl.Growth(1));
    }

    [Fact]
    public void TheBoundsAreWithinAPercentOfWhereTheClampStartsToDecide()
    {
        // Not so loose that the root is taken where the clamp decides anyway (the shortcut would save nothing there).
        double full = Math.Pow(StepControl.Safety / StepControl.MaxGrowth, 5);
        double none = Math.Pow(StepControl.Safety, 5);
        Assert.InRange(StepControl.FullGrowthError, 0.99 * full, full);
        Assert.InRange(StepControl.NoGrowthError, none, 1.01 * none);
    }

    [Fact]
    public void ThePredictiveCapIsGustafssonsFactorAndOnlyEverCaps()
    {
        // Against the factor written as Hairer and Wanner write it, with Math.Pow: Safety (h_n / h_n-1) err_n^(-1/5)
        // (err_n-1 / err_n)^(1/5), taken where it is below the plain factor, and never below the least.
        var random = new Random(5);
        int capped = 0;
        for (int i = 0; i < 20_000; i++)
        {
            double err = Math.Pow(10, -6 * random.NextDouble()), errPrevious = Math.Pow(10, -6 * random.NextDouble());
            double h = 0.5 + random.NextDouble(), hPrevious = 0.5 + random.NextDouble();
            double plain = StepControl.Growth(err);
            double factor = StepControl.PredictiveGrowth(plain, h, hPrevious, StepControl.PredictiveRoot(err), StepControl.PredictiveRoot(errPrevious));
            double gustafsson = StepControl.Safety * (h / hPrevious) * Math.Pow(err, -0.2) * Math.Pow(errPrevious / err, 0.2);
            double expected = Math.Max(StepControl.MinPredictiveGrowth, Math.Min(plain, gustafsson));
            Assert.Equal(expected, factor, 1e-12 * expected);
            Assert.InRange(factor, StepControl.MinPredictiveGrowth, plain);
            capped += factor < plain ? 1 : 0;
        }

        Assert.InRange(capped, 2_000, 18_000);

        // An error that doubled from one step of the same length to the next: the plain factor less 2^(1/5).
        double doubled = StepControl.PredictiveGrowth(StepControl.Growth(0.5), 1, 1, StepControl.PredictiveRoot(0.5), StepControl.PredictiveRoot(0.25));
        Assert.Equal(StepControl.Safety * Math.Pow(0.5, -0.2) * Math.Pow(2, -0.2), doubled, 1e-14);

        // No step before (a ray's first), or an error of 0 (no root): the plain factor.
        Assert.Equal(StepControl.Growth(0.3), StepControl.PredictiveGrowth(StepControl.Growth(0.3), 1, 0, StepControl.PredictiveRoot(0.3), 0));
        Assert.Equal(StepControl.MaxGrowth, StepControl.PredictiveGrowth(StepControl.Growth(0), 1, 1, StepControl.PredictiveRoot(0), StepControl.PredictiveRoot(0.1)));
    }
}
