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
}
