using System;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Tests.Numerics;

/// <summary>y'' = -y as [y, y']: exact solution (sin t, cos t) from (0, 1).</summary>
internal readonly struct HarmonicOscillator : IOdeSystem
{
    public int Dimension => 2;

    public void Evaluate(ReadOnlySpan<double> y, Span<double> dydt)
    {
        dydt[0] = y[1];
        dydt[1] = -y[0];
    }

    public double Project(Span<double> y) => 0;
}

/// <summary>y' = y^2 from y(0) = 1: blows up at t = 1, so no step size is small enough near it.</summary>
internal readonly struct BlowUp : IOdeSystem
{
    public int Dimension => 1;

    public void Evaluate(ReadOnlySpan<double> y, Span<double> dydt)
    {
        dydt[0] = y[0] * y[0];
    }

    public double Project(Span<double> y) => 0;
}

internal static class Integrate
{
    /// <summary>Fixed steps of h up to time T (T/h must be whole), returning y[0] at T.</summary>
    public static double Fixed<TSystem>(TSystem system, ReadOnlySpan<double> y0, double h, int steps)
        where TSystem : struct, IOdeSystem
    {
        Span<double> work = stackalloc double[CashKarpIntegrator<TSystem>.WorkspacePerComponent * system.Dimension];
        var control = new StepControl(1, 1, 1e-300, 1e300);
        var integrator = new CashKarpIntegrator<TSystem>(system, control, work);
        integrator.Reset(y0);
        for (int i = 0; i < steps; i++)
        {
            integrator.StepExact(h);
            integrator.Commit();
        }

        return integrator.State[0];
    }

    /// <summary>Adaptive integration to exactly time T (the last step is shortened), returning y[0] at T.</summary>
    public static double Adaptive<TSystem>(TSystem system, ReadOnlySpan<double> y0, double tolerance, double endTime, out long evaluations)
        where TSystem : struct, IOdeSystem
    {
        Span<double> work = stackalloc double[CashKarpIntegrator<TSystem>.WorkspacePerComponent * system.Dimension];
        var control = new StepControl(tolerance, tolerance, 1e-14, 10);
        var integrator = new CashKarpIntegrator<TSystem>(system, control, work);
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
