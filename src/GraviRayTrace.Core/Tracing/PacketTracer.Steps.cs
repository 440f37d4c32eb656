using System;
using System.Numerics;
using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

// The packet's arithmetic: first steps, the Cash-Karp stages and the commit, each stage a method of its own.
internal partial struct PacketTracer<TLanes>
    where TLanes : struct, ILanes<TLanes>
{
    /// <summary>
    /// The starts of the rays from <paramref name="first"/> on, a packet of them at once: the scalar Begin's
    /// derivative and <see cref="CashKarpIntegrator{TSystem, TState}.InitialStep"/>, in its operations and order.
    /// A lane whose root lies outside the fixed root's range (none a camera starts) takes the scalar code's own.
    /// </summary>
    /// <remarks>One ray at a time, a ray's start was about a sixteenth of a packet's time at the frame's tolerance.</remarks>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private void PrepareStarts(int first, ReadOnlySpan<RayStart> starts, in TraceBounds bounds, in TraceSettings settings)
    {
        _startFirst = first;
        _startCount = Math.Min(Lanes, starts.Length - first);
        for (int k = 0; k < Lanes; k++)
        {
            // Lanes past the last ray repeat the first, so that every lane holds numbers a ray has.
            int index = k < _startCount ? first + k : first;
            RayStart start = RayTracer.ThroughThePole(starts[index], out _);
            for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
            {
                _startY[i][k] = start.State[i];
            }

            double tolerance = settings.ToleranceFor(starts[index]);
            if (!(tolerance > 0 && double.IsFinite(tolerance)))
            {
                // StepControl's own check, so that a bad tolerance throws as it does one ray at a time.
                _ = new StepControl(tolerance, tolerance, TraceSettings.MinStep, TraceSettings.MaxStep);
            }

            _startTolerance[k] = tolerance;
            KerrPhotonSystem.CheckSpin(start.Constants, bounds.Metric);
            SetConstants(ref _startConstants, k, start.Constants);
        }

        var c = new VectorConstants<TLanes>(ref _startConstants);
        TLanes y0 = Load(ref _startY[0]), y1 = Load(ref _startY[1]), y2 = Load(ref _startY[2]), y3 = Load(ref _startY[3]), y4 = Load(ref _startY[4]);
        Evaluate(c, y0, y2, out TLanes f1, out TLanes f3, out TLanes f4);
        TLanes f0 = y1, f2 = y3;
        StoreStage(ref _startDydt, f0, f1, f2, f3, f4);

        // InitialStep's d0 and d1, its Euler trial h0, the derivative there and d2 from its change, then the step.
        TLanes tol = Load(ref _startTolerance);
        TLanes d0 = V(0), d1 = V(0);
        CashKarpStages.FirstScales(ref d0, ref d1, y0, f0, tol, tol);
        CashKarpStages.FirstScales(ref d0, ref d1, y1, f1, tol, tol);
        CashKarpStages.FirstScales(ref d0, ref d1, y2, f2, tol, tol);
        CashKarpStages.FirstScales(ref d0, ref d1, y3, f3, tol, tol);
        CashKarpStages.FirstScales(ref d0, ref d1, y4, f4, tol, tol);
        TLanes h0 = CashKarpStages.FirstTrial(d0, d1, TraceSettings.MaxStep);
        TLanes g0 = y1 + (h0 * f1), g2 = y3 + (h0 * f3);
        Evaluate(c, y0 + (h0 * f0), y2 + (h0 * f2), out TLanes g1, out TLanes g3, out TLanes g4);
        TLanes d2 = V(0);
        d2 = CashKarpStages.FirstChange(d2, y0, f0, g0, tol, tol);
        d2 = CashKarpStages.FirstChange(d2, y1, f1, g1, tol, tol);
        d2 = CashKarpStages.FirstChange(d2, y2, f2, g2, tol, tol);
        d2 = CashKarpStages.FirstChange(d2, y3, f3, g3, tol, tol);
        d2 = CashKarpStages.FirstChange(d2, y4, f4, g4, tol, tol);
        Store(CashKarpStages.FirstStep(h0, d1, d2, TraceSettings.MinStep, TraceSettings.MaxStep, out TLanes outOfRange), ref _startH);
        for (uint other = TLanes.Bits(outOfRange); other != 0; other &= other - 1)
        {
            int k = BitOperations.TrailingZeroCount(other);
            if (k < _startCount)
            {
                var integrator = RayTracer.Begin(RayTracer.ThroughThePole(starts[first + k], out _), bounds, _startTolerance[k]);
                _startH[k] = integrator.InitialStep();
            }
        }
    }

    /// <summary>
    /// <see cref="CashKarpIntegrator{TSystem, TState}.StepExact"/> on every lane with its own step: the proposal
    /// and the error norm.
    /// </summary>
    /// <remarks>
    /// One method per stage, each reading its inputs from the packet: so every one stays small enough for the JIT
    /// to inline all of its lane operations (one method for all six stages made it give up and call them). Phi
    /// (component 4) is not an input of the equations: its stage values are used only in the proposal.
    /// </remarks>
    private void StepExact()
    {
        var c = new VectorConstants<TLanes>(ref _constants);
        Stage2(c);
        Stage3(c);
        Stage4(c);
        Stage5(c);
        Stage6(c);
        Proposal();
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Stage2(VectorConstants<TLanes> c)
    {
        TLanes h = Load(ref _hTry);
        TLanes u = CashKarpStages.Stage2(Load(ref _y[0]), h, Load(ref _dydt[0]));
        TLanes pu = CashKarpStages.Stage2(Load(ref _y[1]), h, Load(ref _dydt[1]));
        TLanes chi = CashKarpStages.Stage2(Load(ref _y[2]), h, Load(ref _dydt[2]));
        TLanes pChi = CashKarpStages.Stage2(Load(ref _y[3]), h, Load(ref _dydt[3]));
        Evaluate(c, u, chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi);
        StoreStage(ref _k[0], pu, dpu, pChi, dpChi, dphi);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Stage3(VectorConstants<TLanes> c)
    {
        TLanes h = Load(ref _hTry);
        TLanes u = CashKarpStages.Stage3(Load(ref _y[0]), h, Load(ref _dydt[0]), Load(ref _k[0][0]));
        TLanes pu = CashKarpStages.Stage3(Load(ref _y[1]), h, Load(ref _dydt[1]), Load(ref _k[0][1]));
        TLanes chi = CashKarpStages.Stage3(Load(ref _y[2]), h, Load(ref _dydt[2]), Load(ref _k[0][2]));
        TLanes pChi = CashKarpStages.Stage3(Load(ref _y[3]), h, Load(ref _dydt[3]), Load(ref _k[0][3]));
        Evaluate(c, u, chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi);
        StoreStage(ref _k[1], pu, dpu, pChi, dpChi, dphi);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Stage4(VectorConstants<TLanes> c)
    {
        TLanes h = Load(ref _hTry);
        TLanes u = CashKarpStages.Stage4(Load(ref _y[0]), h, Load(ref _dydt[0]), Load(ref _k[0][0]), Load(ref _k[1][0]));
        TLanes pu = CashKarpStages.Stage4(Load(ref _y[1]), h, Load(ref _dydt[1]), Load(ref _k[0][1]), Load(ref _k[1][1]));
        TLanes chi = CashKarpStages.Stage4(Load(ref _y[2]), h, Load(ref _dydt[2]), Load(ref _k[0][2]), Load(ref _k[1][2]));
        TLanes pChi = CashKarpStages.Stage4(Load(ref _y[3]), h, Load(ref _dydt[3]), Load(ref _k[0][3]), Load(ref _k[1][3]));
        Evaluate(c, u, chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi);
        StoreStage(ref _k[2], pu, dpu, pChi, dpChi, dphi);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Stage5(VectorConstants<TLanes> c)
    {
        TLanes h = Load(ref _hTry);
        TLanes u = CashKarpStages.Stage5(Load(ref _y[0]), h, Load(ref _dydt[0]), Load(ref _k[0][0]), Load(ref _k[1][0]), Load(ref _k[2][0]));
        TLanes pu = CashKarpStages.Stage5(Load(ref _y[1]), h, Load(ref _dydt[1]), Load(ref _k[0][1]), Load(ref _k[1][1]), Load(ref _k[2][1]));
        TLanes chi = CashKarpStages.Stage5(Load(ref _y[2]), h, Load(ref _dydt[2]), Load(ref _k[0][2]), Load(ref _k[1][2]), Load(ref _k[2][2]));
        TLanes pChi = CashKarpStages.Stage5(Load(ref _y[3]), h, Load(ref _dydt[3]), Load(ref _k[0][3]), Load(ref _k[1][3]), Load(ref _k[2][3]));
        Evaluate(c, u, chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi);
        StoreStage(ref _k[3], pu, dpu, pChi, dpChi, dphi);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Stage6(VectorConstants<TLanes> c)
    {
        TLanes h = Load(ref _hTry);
        TLanes u = CashKarpStages.Stage6(Load(ref _y[0]), h, Load(ref _dydt[0]), Load(ref _k[0][0]), Load(ref _k[1][0]), Load(ref _k[2][0]), Load(ref _k[3][0]));
        TLanes pu = CashKarpStages.Stage6(Load(ref _y[1]), h, Load(ref _dydt[1]), Load(ref _k[0][1]), Load(ref _k[1][1]), Load(ref _k[2][1]), Load(ref _k[3][1]));
        TLanes chi = CashKarpStages.Stage6(Load(ref _y[2]), h, Load(ref _dydt[2]), Load(ref _k[0][2]), Load(ref _k[1][2]), Load(ref _k[2][2]), Load(ref _k[3][2]));
        TLanes pChi = CashKarpStages.Stage6(Load(ref _y[3]), h, Load(ref _dydt[3]), Load(ref _k[0][3]), Load(ref _k[1][3]), Load(ref _k[2][3]), Load(ref _k[3][3]));
        Evaluate(c, u, chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi);
        StoreStage(ref _k[4], pu, dpu, pChi, dpChi, dphi);
    }

    /// <summary>The fifth-order proposal and the error norm, from the six stages, in the scalar step's order.</summary>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private void Proposal()
    {
        TLanes h = Load(ref _hTry);
        TLanes norm = V(0);

        // Each lane's own tolerance, absolute and relative alike, as its ray's scalar StepControl has it.
        TLanes absolute = Load(ref _tolerance), relative = absolute;
        for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
        {
            // KerrPhotonSystem.Threshold: p_chi's bound, 0 for the others.
            TLanes threshold = i == KerrPhotonSystem.PChi ? Load(ref _constants.PolarMomentumBound) : V(0);
            TLanes y = Load(ref _y[i]), k1 = Load(ref _dydt[i]), k3 = Load(ref _k[1][i]), k4 = Load(ref _k[2][i]), k5 = Load(ref _k[3][i]), k6 = Load(ref _k[4][i]);
            TLanes yNew = CashKarpStages.Fifth(y, h, k1, k3, k4, k6);
            norm = TLanes.Max(norm, CashKarpStages.ErrorShare(y, yNew, h, k1, k3, k4, k5, k6, absolute, relative, threshold));
            Store(yNew, ref _yNew[i]);
        }

        Store(CashKarpStages.Norm(norm), ref _error);
    }

    /// <summary>
    /// <see cref="CashKarpIntegrator{TSystem, TState}.Commit"/> for the lanes marked: project the proposal, make it
    /// the state, evaluate its derivative. Unmarked lanes keep their state.
    /// </summary>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private void CommitMarked()
    {
        if (TLanes.All(~Load(ref _commit)))
        {
            return;
        }

        var c = new VectorConstants<TLanes>(ref _constants);
        TLanes u = Load(ref _yNew[0]), pu = Load(ref _yNew[1]), chi = Load(ref _yNew[2]), pChi = Load(ref _yNew[3]), phi = Load(ref _yNew[4]);
        Project(c, ref u, ref pu, ref chi, ref pChi, out TLanes projection);
        Evaluate(c, u, chi, out TLanes d1, out TLanes d3, out TLanes d4);
        TLanes d0 = pu, d2 = pChi;
        TLanes m = Load(ref _commit);
        Blend(ref _y[0], m, u);
        Blend(ref _y[1], m, pu);
        Blend(ref _y[2], m, chi);
        Blend(ref _y[3], m, pChi);
        Blend(ref _y[4], m, phi);
        Blend(ref _dydt[0], m, d0);
        Blend(ref _dydt[1], m, d1);
        Blend(ref _dydt[2], m, d2);
        Blend(ref _dydt[3], m, d3);
        Blend(ref _dydt[4], m, d4);

        // The scalar Commit's bookkeeping and the loop's Mino, in its order.
        Blend(ref _maxProjection, m, TLanes.Max(Load(ref _maxProjection), projection));
        Blend(ref _evaluations, m, Load(ref _evaluations) + V(1));
        Blend(ref _accepted, m, Load(ref _accepted) + V(1));
        Blend(ref _mino, m, Load(ref _mino) + Load(ref _hTaken));
        Store(V(0), ref _commit);
    }

    /// <summary>
    /// <see cref="KerrEquations.Derivatives{T, TC}"/> as a call of its own, so that the stages' own lane operations stay
    /// inlined: dp_u, dp_χ and dφ (du = p_u and dχ = p_χ the caller has).
    /// </summary>
    /// <remarks>
    /// The lanes go in by reference, and the copies are left to the caller, whose values are in registers: a struct
    /// copied here is copied in 32-byte pieces that the caller's 64-byte loads cannot be forwarded from.
    /// </remarks>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private static void Evaluate(VectorConstants<TLanes> c, in TLanes u, in TLanes chi, out TLanes dpu, out TLanes dpChi, out TLanes dphi) =>
        KerrEquations.Derivatives(c, u, chi, out dpu, out dpChi, out dphi);

    /// <summary><see cref="KerrEquations.Project{T, TC}"/> as a call of its own.</summary>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private static void Project(VectorConstants<TLanes> c, ref TLanes u, ref TLanes pu, ref TLanes chi, ref TLanes pChi, out TLanes projection) =>
        KerrEquations.Project(c, ref u, ref pu, ref chi, ref pChi, out projection);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void StoreStage(ref LaneState k, TLanes k0, TLanes k1, TLanes k2, TLanes k3, TLanes k4)
    {
        Store(k0, ref k[0]);
        Store(k1, ref k[1]);
        Store(k2, ref k[2]);
        Store(k3, ref k[3]);
        Store(k4, ref k[4]);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void Blend(ref LaneDoubles lanes, TLanes mask, TLanes value) =>
        Store(TLanes.Select(mask, value, Load(ref lanes)), ref lanes);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static TLanes Load(ref LaneDoubles lanes) => TLanes.Load(ref lanes[0]);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void Store(TLanes v, ref LaneDoubles lanes) => TLanes.Store(v, ref lanes[0]);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static TLanes V(double x) => TLanes.Create(x);
}
