using System.Runtime.CompilerServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// The arithmetic of one Cash-Karp 5(4) step and of the first step's estimate, per state component, written once for
/// every width: <see cref="CashKarpIntegrator{TSystem, TState}"/> calls it on one lane (<see cref="Lane1"/>), the
/// packet tracer on sixteen, so their steps are the same bits by construction (the same operations in the same order,
/// sums taken left to right, no fused multiply-add).
/// </summary>
/// <remarks>
/// Coefficients: J. R. Cash and A. H. Karp, ACM TOMS 16 (1990) 201, Table 1 (Numerical Recipes 2nd ed. eq. 16.2.6).
/// The nodes (1/5, 3/10, 3/5, 1, 7/8) are not needed: the systems are autonomous.
/// </remarks>
internal static class CashKarpStages
{
    // Coupling coefficients.
    public const double A21 = 1.0 / 5.0;
    public const double A31 = 3.0 / 40.0, A32 = 9.0 / 40.0;
    public const double A41 = 3.0 / 10.0, A42 = -9.0 / 10.0, A43 = 6.0 / 5.0;
    public const double A51 = -11.0 / 54.0, A52 = 5.0 / 2.0, A53 = -70.0 / 27.0, A54 = 35.0 / 27.0;
    public const double A61 = 1631.0 / 55296.0, A62 = 175.0 / 512.0, A63 = 575.0 / 13824.0;
    public const double A64 = 44275.0 / 110592.0, A65 = 253.0 / 4096.0;

    // Fifth-order weights (propagated: local extrapolation) and their differences to the fourth-order ones (the error).
    public const double B1 = 37.0 / 378.0, B3 = 250.0 / 621.0, B4 = 125.0 / 594.0, B6 = 512.0 / 1771.0;
    public const double E1 = B1 - (2825.0 / 27648.0);
    public const double E3 = B3 - (18575.0 / 48384.0);
    public const double E4 = B4 - (13525.0 / 55296.0);
    public const double E5 = -277.0 / 14336.0;
    public const double E6 = B6 - 0.25;

    /// <summary>The second stage's input: y + (h a21) k1.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Stage2<T>(T y, T h, T k1)
        where T : struct, ILanes<T> => y + ((h * T.Create(A21)) * k1);

    /// <summary>The third stage's input: y + h (a31 k1 + a32 k2).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Stage3<T>(T y, T h, T k1, T k2)
        where T : struct, ILanes<T> => y + (h * ((T.Create(A31) * k1) + (T.Create(A32) * k2)));

    /// <summary>The fourth stage's input.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Stage4<T>(T y, T h, T k1, T k2, T k3)
        where T : struct, ILanes<T> => y + (h * (((T.Create(A41) * k1) + (T.Create(A42) * k2)) + (T.Create(A43) * k3)));

    /// <summary>The fifth stage's input.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Stage5<T>(T y, T h, T k1, T k2, T k3, T k4)
        where T : struct, ILanes<T> => y + (h * ((((T.Create(A51) * k1) + (T.Create(A52) * k2)) + (T.Create(A53) * k3)) + (T.Create(A54) * k4)));

    /// <summary>The sixth stage's input.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Stage6<T>(T y, T h, T k1, T k2, T k3, T k4, T k5)
        where T : struct, ILanes<T> =>
        y + (h * (((((T.Create(A61) * k1) + (T.Create(A62) * k2)) + (T.Create(A63) * k3)) + (T.Create(A64) * k4)) + (T.Create(A65) * k5)));

    /// <summary>The fifth-order solution (k2 has weight 0).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Fifth<T>(T y, T h, T k1, T k3, T k4, T k6)
        where T : struct, ILanes<T> => y + (h * ((((T.Create(B1) * k1) + (T.Create(B3) * k3)) + (T.Create(B4) * k4)) + (T.Create(B6) * k6)));

    /// <summary>
    /// One component's share of the error norm: |fifth - fourth order| / (absolute + relative max(|y|, |y_new|,
    /// threshold)), the norm being the largest share (<see cref="StepControl"/>).
    /// </summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T ErrorShare<T>(T y, T yNew, T h, T k1, T k3, T k4, T k5, T k6, T absolute, T relative, T threshold)
        where T : struct, ILanes<T>
    {
        T err = h * (((((T.Create(E1) * k1) + (T.Create(E3) * k3)) + (T.Create(E4) * k4)) + (T.Create(E5) * k5)) + (T.Create(E6) * k6));
        T scale = absolute + (relative * T.Max(T.Max(T.Abs(y), T.Abs(yNew)), threshold));
        return T.Abs(err) / scale;
    }

    /// <summary>The error norm as the step control reads it: a NaN (a stage left the domain) is an unambiguous rejection.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T Norm<T>(T norm)
        where T : struct, ILanes<T> => T.Select(T.IsNaN(norm), T.Create(double.PositiveInfinity), norm);

    /// <summary>
    /// The first step's scales (Hairer, Norsett and Wanner, Solving ODE I, II.4): d0 = max |y_i| / sc_i and
    /// d1 = max |f_i| / sc_i, sc_i = absolute + relative |y_i|, taken one component at a time.
    /// </summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void FirstScales<T>(ref T d0, ref T d1, T y, T f, T absolute, T relative)
        where T : struct, ILanes<T>
    {
        T scale = absolute + (relative * T.Abs(y));
        d0 = T.Max(d0, T.Abs(y) / scale);
        d1 = T.Max(d1, T.Abs(f) / scale);
    }

    /// <summary>The first step's explicit Euler trial h0 = 0.01 d0 / d1 (1e-6 where either is below 1e-5), at most the largest step.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T FirstTrial<T>(T d0, T d1, double maxStep)
        where T : struct, ILanes<T>
    {
        T small = T.Create(1e-5);
        T h0 = T.Select(T.Less(d0, small) | T.Less(d1, small), T.Create(1e-6), (T.Create(0.01) * d0) / d1);
        return T.Min(h0, T.Create(maxStep));
    }

    /// <summary>The first step's d2 taken one component at a time: max |f(y + h0 f)_i - f_i| / sc_i (divided by h0 in <see cref="FirstStep"/>).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T FirstChange<T>(T d2, T y, T f, T fTrial, T absolute, T relative)
        where T : struct, ILanes<T> => T.Max(d2, T.Abs(fTrial - f) / (absolute + (relative * T.Abs(y))));

    /// <summary>
    /// The first step: min(100 h0, (0.01 / max(d1, d2 / h0))^(1/5)), within the step limits, the root by the step
    /// control's fixed root. Lanes whose argument lies outside that root's range (no ray a camera starts) are marked
    /// in <paramref name="outOfRange"/> for the general root.
    /// </summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T FirstStep<T>(T h0, T d1, T d2, double minStep, double maxStep, out T outOfRange)
        where T : struct, ILanes<T>
    {
        T dMax = T.Max(d1, d2 / h0);
        T x = T.Create(0.01) / dMax;
        T tiny = T.LessOrEqual(dMax, T.Create(1e-15));
        T fixedRange = T.LessOrEqual(T.Create(DetMath.FixedRootLeast), x) & T.LessOrEqual(x, T.Create(DetMath.FixedRootMost));
        outOfRange = ~(tiny | fixedRange);
        T h1 = T.Select(tiny, T.Max(T.Create(1e-6), h0 * T.Create(1e-3)), T.Create(1) / DetMath.InverseFifthRootFixed(T.Select(fixedRange, x, T.Create(1))));
        return Clamp(T.Min(T.Create(100) * h0, h1), minStep, maxStep);
    }

    /// <summary><see cref="FirstStep"/> for a lane out of the fixed root's range: the general root, (0.01 / dMax)^(1/5).</summary>
    public static double FirstStepGeneral(double h0, double d1, double d2, double minStep, double maxStep)
    {
        double x = 0.01 / System.Math.Max(d1, d2 / h0);
        return Clamp<Lane1>(System.Math.Min(100 * h0, 1.0 / DetMath.InverseFifthRoot(x)), minStep, maxStep).Value;
    }

    /// <summary>Math.Clamp(h, min, max) per lane (NaN stays NaN).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static T Clamp<T>(T h, double min, double max)
        where T : struct, ILanes<T> =>
        T.Select(T.Less(h, T.Create(min)), T.Create(min), T.Select(T.Greater(h, T.Create(max)), T.Create(max), h));
}
