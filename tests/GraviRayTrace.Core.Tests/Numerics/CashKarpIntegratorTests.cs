using System;
using GraviRayTrace.Numerics;
using Xunit;

namespace GraviRayTrace.Tests.Numerics;

public class CashKarpIntegratorTests
{
    [Fact]
    public void FixedStepGlobalErrorFallsAsTheFifthPowerOfTheStep()
    {
        // y'' = -y to T = 8 has the exact solution sin(8); halving h must divide the error by 2^5.
        Vec2 y0 = Vec2.Of(0, 1);
        double previous = double.NaN;
        for (int steps = 20; steps <= 160; steps *= 2)
        {
            double error = Math.Abs(Integrate.Fixed(new HarmonicOscillator(), y0, 8.0 / steps, steps) - Math.Sin(8));
            if (!double.IsNaN(previous))
            {
                double order = Math.Log2(previous / error);
                Assert.InRange(order, 4.7, 5.3);
            }

            previous = error;
        }
    }

    [Fact]
    public void AdaptiveGlobalErrorIsProportionalToTheTolerance()
    {
        // Error per step control with local extrapolation: global error ~ tolerance^1 (slope 1 in log-log).
        Vec2 y0 = Vec2.Of(0, 1);
        double[] tolerances = [1e-5, 1e-7, 1e-9, 1e-11];
        double[] errors = new double[tolerances.Length];
        for (int i = 0; i < tolerances.Length; i++)
        {
            errors[i] = Math.Abs(Integrate.Adaptive(new HarmonicOscillator(), y0, tolerances[i], 20, out _) - Math.Sin(20));
            Assert.True(errors[i] < 100 * tolerances[i], $"error {errors[i]} at tolerance {tolerances[i]}");
        }

        double slope = Math.Log(errors[0] / errors[^1]) / Math.Log(tolerances[0] / tolerances[^1]);
        Assert.InRange(slope, 0.85, 1.15);
    }

    [Fact]
    public void WorkFollowsTheOrder()
    {
        // Steps ~ tolerance^(-1/5): a 10^4 tighter tolerance costs about 10^(4/5) = 6.3 times the evaluations.
        Vec2 y0 = Vec2.Of(0, 1);
        Integrate.Adaptive(new HarmonicOscillator(), y0, 1e-6, 20, out long loose);
        Integrate.Adaptive(new HarmonicOscillator(), y0, 1e-10, 20, out long tight);
        Assert.InRange((double)tight / loose, 4.5, 8.5);
    }

    [Fact]
    public void EmbeddedErrorEstimateIsOfFifthOrderInTheStep()
    {
        // The 5(4) pair's estimate is the fourth-order solution's local error, ~ h^5.
        var integrator = new CashKarpIntegrator<HarmonicOscillator, Vec2>(new HarmonicOscillator(), new StepControl(1, 0, 1e-12, 10));
        integrator.Reset(Vec2.Of(0, 1));
        double e1 = integrator.StepExact(0.1);
        double e2 = integrator.StepExact(0.05);
        Assert.InRange(Math.Log2(e1 / e2), 4.7, 5.3);
    }

    [Fact]
    public void AThresholdJudgesAComponentNearZeroAgainstItsSwing()
    {
        // From (1, 0), y' = -sin t is near 0: relative to |y'| alone its error counts about 1 / sin(0.1) = 10 times
        // more than relative to a threshold of 1, its swing. Where |y'| reaches the threshold, it changes nothing.
        var control = new StepControl(1e-300, 1e-6, 1e-12, 10);
        var plain = new CashKarpIntegrator<ThresholdOscillator, Vec2>(new ThresholdOscillator(0), control);
        var held = new CashKarpIntegrator<ThresholdOscillator, Vec2>(new ThresholdOscillator(1), control);
        plain.Reset(Vec2.Of(1, 0));
        held.Reset(Vec2.Of(1, 0));
        double plainError = plain.StepExact(0.1), heldError = held.StepExact(0.1);
        Assert.InRange(plainError / heldError, 5, 10.1);

        plain.Reset(Vec2.Of(0, 1));
        held.Reset(Vec2.Of(0, 1));
        Assert.Equal(plain.StepExact(0.1), held.StepExact(0.1));
    }

    [Fact]
    public void ASingularityEndsInStepUnderflowNotAHang()
    {
        var integrator = new CashKarpIntegrator<BlowUp, Vec1>(new BlowUp(), new StepControl(1e-10, 1e-10, 1e-12, 1));
        integrator.Reset(Vec1.Of(1));
        double h = 0.01;
        int accepted = 0;
        while (integrator.TryAdvance(ref h, 1, out _))
        {
            integrator.Commit();
            accepted++;
            Assert.True(accepted < 100_000, "the integrator never gave up");
        }

        Assert.True(integrator.State[0] > 1e6, "it should have followed the solution close to the blow-up");
        Assert.True(h < 1e-12);
    }

    [Fact]
    public void NonFiniteStagesAreRejectedNotAccepted()
    {
        // Past t = 1 the stage values overflow; such a trial must never be accepted.
        var integrator = new CashKarpIntegrator<BlowUp, Vec1>(new BlowUp(), new StepControl(1e-6, 1e-6, 1e-300, 100));
        integrator.Reset(Vec1.Of(1));
        double h = 50;
        Assert.True(integrator.TryAdvance(ref h, 50, out double taken));
        Assert.True(double.IsFinite(integrator.Proposed[0]));
        Assert.True(taken < 1);
        Assert.True(integrator.RejectedSteps > 0);
    }

    [Theory]
    [InlineData(double.NaN)]
    [InlineData(double.NegativeInfinity)]
    public void ANaNStepCapFailsAtOnceInsteadOfLoopingForever(double cap)
    {
        // NaN * 0.1 is NaN and "NaN < minimum" is false: a shrink loop guarded that way never ended.
        var integrator = new CashKarpIntegrator<HarmonicOscillator, Vec2>(new HarmonicOscillator(), new StepControl(1e-9, 1e-9, 1e-18, 1));
        integrator.Reset(Vec2.Of(0, 1));
        double h = 0.1;
        Assert.False(integrator.TryAdvance(ref h, cap, out _));
        Assert.True(integrator.RejectedSteps < 100);
    }

    [Fact]
    public void AStateOfTheWrongSizeIsRefused()
    {
        Assert.Throws<ArgumentException>(() => new CashKarpIntegrator<Mismatched, Vec2>(new Mismatched(), new StepControl(1, 1, 1e-12, 1)).Evaluations);
    }

    [Fact]
    public void StepsAllocateNothing()
    {
        Vec2 y0 = Vec2.Of(0, 1);
        Integrate.Adaptive(new HarmonicOscillator(), y0, 1e-9, 50, out _);
        long before = GC.GetAllocatedBytesForCurrentThread();
        Integrate.Adaptive(new HarmonicOscillator(), y0, 1e-9, 50, out long evaluations);
        long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
        Assert.True(evaluations > 100);
        Assert.Equal(0, allocated);
    }
}
