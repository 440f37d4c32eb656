using System;
using BenchmarkDotNet.Attributes;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Benchmarks;

/// <summary>The right-hand side and one Cash-Karp step of the Kerr photon system.</summary>
[MemoryDiagnoser]
public class NumericsBenchmarks
{
    private KerrState _state;
    private KerrState _derivative;
    private KerrPhotonSystem _system;
    private StepControl _control;

    [GlobalSetup]
    public void Setup()
    {
        _system = new KerrPhotonSystem(PhotonConstants.FromImagePlane(0.9, Math.Sin(1.4), Math.Cos(1.4), 8, 3));
        _control = new StepControl(1e-9, 1e-9, 1e-18, 1);
        double[] state = [0.05, 0.7, 1.1, -4.0, 0.3];
        for (int i = 0; i < state.Length; i++)
        {
            _state[i] = state[i];
        }
    }

    /// <summary>One evaluation of the geodesic equations (one sin/cos pair).</summary>
    [Benchmark]
    public double Rhs()
    {
        _system.Evaluate(_state, ref _derivative);
        return _derivative[4];
    }

    /// <summary>One Cash-Karp step with error estimate and commit: six evaluations and the projection.</summary>
    [Benchmark]
    public double CashKarpStep()
    {
        var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(_system, _control);
        integrator.Reset(_state);
        integrator.StepExact(1e-3);
        integrator.Commit();
        return integrator.State[0];
    }
}
