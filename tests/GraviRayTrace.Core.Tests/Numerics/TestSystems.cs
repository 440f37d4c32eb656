using System;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Tests.Numerics;

/// <summary>A state of one double.</summary>
[InlineArray(1)]
internal struct Vec1
{
    private double _element0;

    public static Vec1 Of(double a)
    {
        Vec1 v = default;
        v[0] = a;
        return v;
    }
}

/// <summary>A state of two doubles.</summary>
[InlineArray(2)]
internal struct Vec2
{
    private double _element0;

    public static Vec2 Of(double a, double b)
    {
        Vec2 v = default;
        v[0] = a;
        v[1] = b;
        return v;
    }
}

/// <summary>y'' = -y as [y, y']: exact solution (sin t, cos t) from (0, 1).</summary>
internal readonly struct HarmonicOscillator : IOdeSystem<Vec2>
{
    public static int Dimension => 2;

    public void Evaluate(in Vec2 y, ref Vec2 dydt)
    {
        dydt[0] = y[1];
        dydt[1] = -y[0];
    }

    public double Project(ref Vec2 y) => 0;

    public double Threshold(int index) => 0;
}

/// <summary>y' = y^2 from y(0) = 1: blows up at t = 1, so no step size is small enough near it.</summary>
internal readonly struct BlowUp : IOdeSystem<Vec1>
{
    public static int Dimension => 1;

    public void Evaluate(in Vec1 y, ref Vec1 dydt)
    {
        dydt[0] = y[0] * y[0];
    }

    public double Project(ref Vec1 y) => 0;

    public double Threshold(int index) => 0;
}

/// <summary>A system that claims more components than its state holds: the integrator must refuse it.</summary>
internal readonly struct Mismatched : IOdeSystem<Vec2>
{
    public static int Dimension => 3;

    public void Evaluate(in Vec2 y, ref Vec2 dydt)
    {
    }

    public double Project(ref Vec2 y) => 0;

    public double Threshold(int index) => 0;
}

/// <summary>The harmonic oscillator with a threshold on y' in the error norm.</summary>
internal readonly struct ThresholdOscillator(double threshold) : IOdeSystem<Vec2>
{
    public static int Dimension => 2;

    public void Evaluate(in Vec2 y, ref Vec2 dydt)
    {
        dydt[0] = y[1];
        dydt[1] = -y[0];
    }

    public double Project(ref Vec2 y) => 0;

    public double Threshold(int index) => index == 1 ? threshold : 0;
}

internal static class Integrate
{
    /// <summary>Fixed steps of h up to time T (T/h must be whole), returning y[0] at T.</summary>
    public static double Fixed<TSystem>(TSystem system, Vec2 y0, double h, int steps)
        where TSystem : struct, IOdeSystem<Vec2>
    {
        var control = new StepControl(1, 1, 1e-300, 1e300);
        var integrator = new CashKarpIntegrator<TSystem, Vec2>(system, control);
        integrator.Reset(y0);
        for (int i = 0; i < steps; i++)
        {
            integrator.StepExact(h);
            integrator.Commit();
        }

        return integrator.State[0];
    }

    /// <summary>Adaptive integration to exactly time T (the last step is shortened), returning y[0] at T.</summary>
    public static double Adaptive<TSystem>(TSystem system, Vec2 y0, double tolerance, double endTime, out long evaluations)
        where TSystem : struct, IOdeSystem<Vec2>
    {
        var control = new StepControl(tolerance, tolerance, 1e-14, 10);
        var integrator = new CashKarpIntegrator<TSystem, Vec2>(system, control);
        integrator.Reset(y0);
        double h = integrator.InitialStep();
        double t = 0;
        while (t < endTime)
        {
            if (!integrator.TryAdvance(ref h, endTime - t, out double taken))
            {
                throw new InvalidOperationException("step underflow");
            }

            integrator.Commit();
            t = taken == endTime - t ? endTime : t + taken;
        }

        evaluations = integrator.Evaluations;
        return integrator.State[0];
    }
}
