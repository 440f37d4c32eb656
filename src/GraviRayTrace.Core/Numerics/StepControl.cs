using System;
using System.Runtime.CompilerServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Settings of the adaptive step-size controller.
/// </summary>
/// <remarks>
/// Error norm: the maximum over components i of |e_i| / (Absolute + Relative * max(|y_i|, |y_new,i|, t_i)), t_i the
/// system's threshold of the component (<see cref="IOdeSystem{TState}.Threshold"/>, 0 for most),
/// where e is the Cash-Karp embedded error estimate (fifth minus fourth order solution). A step is
/// accepted when the norm is at most 1. The fifth-order solution is propagated (local extrapolation).
/// </remarks>
public readonly record struct StepControl
{
    /// <summary>Creates step control settings.</summary>
    /// <param name="absolute">Absolute tolerance, &gt; 0.</param>
    /// <param name="relative">Relative tolerance, &gt;= 0.</param>
    /// <param name="minStep">Smallest step size; a step that would need less fails.</param>
    /// <param name="maxStep">Largest step size.</param>
    public StepControl(double absolute, double relative, double minStep, double maxStep)
    {
        if (!(absolute > 0) || !double.IsFinite(absolute))
        {
            throw new ArgumentOutOfRangeException(nameof(absolute), absolute, "must be a finite number > 0");
        }

        if (!(relative >= 0) || !double.IsFinite(relative))
        {
            throw new ArgumentOutOfRangeException(nameof(relative), relative, "must be a finite number >= 0");
        }

        if (!(minStep > 0) || !(maxStep >= minStep))
        {
            throw new ArgumentOutOfRangeException(nameof(minStep), minStep, "need 0 < minStep <= maxStep");
        }

        Absolute = absolute;
        Relative = relative;
        MinStep = minStep;
        MaxStep = maxStep;
    }

    /// <summary>Gets the absolute tolerance.</summary>
    public double Absolute { get; }

    /// <summary>Gets the relative tolerance.</summary>
    public double Relative { get; }

    /// <summary>Gets the smallest allowed step.</summary>
    public double MinStep { get; }

    /// <summary>Gets the largest allowed step.</summary>
    public double MaxStep { get; }

    /// <summary>Safety factor applied to the optimal step estimate.</summary>
    public const double Safety = 0.9;

    /// <summary>The most a step may grow from one accepted step to the next.</summary>
    public const double MaxGrowth = 5.0;

    /// <summary>The most a rejected step shrinks in one retry.</summary>
    public const double MaxShrink = 0.1;

    /// <summary>
    /// At or below this error norm an accepted step grows by <see cref="MaxGrowth"/> whatever its root: Safety x
    /// err^(-1/5) is at least 5.005 there (the bound is (Safety / MaxGrowth)^5 = 1.8896e-4 less 0.5 %), far more than
    /// the root's rounding can move it, so the root need not be taken.
    /// </summary>
    public const double FullGrowthError = 1.88e-4;

    /// <summary>
    /// At or above this error norm an accepted step keeps its size whatever its root: Safety x err^(-1/5) is at most
    /// 0.99989 there (the bound is Safety^5 = 0.59049 plus 0.02 %), below the floor of 1.
    /// </summary>
    public const double NoGrowthError = 0.5906;

    /// <summary>
    /// The factor an accepted step of error norm <paramref name="err"/> (0 to 1) grows by: Safety x err^(-1/5), kept
    /// within 1 to <see cref="MaxGrowth"/>. The root, the costly part, is taken only between the two bounds where
    /// the clamp does not decide, and from basic operations only, so step sequences are the same on every machine.
    /// </summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <returns>From 1 to <see cref="MaxGrowth"/>.</returns>
    public static double Growth(double err) => Growth(err, RootNeeded(err) ? Safety * DetMath.InverseFifthRootFixed(err) : double.NaN);

    /// <summary><see cref="Growth(double)"/> with Safety x err^(-1/5) taken already.</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <param name="safetyTimesRoot">Safety x err^(-1/5); read only where <see cref="RootNeeded"/> is true.</param>
    /// <returns>From 1 to <see cref="MaxGrowth"/>.</returns>
    public static double Growth(double err, double safetyTimesRoot) => Growth<Lane1>(err, safetyTimesRoot).Value;

    /// <summary><see cref="Growth(double, double)"/> per lane: the one formula of every width.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static T Growth<T>(T err, T safetyTimesRoot)
        where T : struct, ILanes<T>
    {
        T full = T.LessOrEqual(err, T.Create(FullGrowthError));
        return T.Select(full, T.Create(MaxGrowth), T.Select(T.LessOrEqual(T.Create(NoGrowthError), err), T.Create(1), T.Min(T.Create(MaxGrowth), T.Max(T.Create(1), safetyTimesRoot))));
    }

    /// <summary>
    /// The factor an accepted step grows by, per lane, as <see cref="CashKarpIntegrator{TSystem, TState}.TryAdvance"/>
    /// takes it: <see cref="Growth(double)"/>, capped by <see cref="PredictiveGrowth"/> in the lanes that have the
    /// predictive control. One root serves both factors where both take it (it is the same fixed root).
    /// </summary>
    /// <typeparam name="T">The lanes.</typeparam>
    /// <param name="err">The accepted step's error norm (read only in lanes accepted: 0 to 1).</param>
    /// <param name="h">The accepted step.</param>
    /// <param name="hPrevious">The accepted step before it, 0 for none.</param>
    /// <param name="rootPrevious">That step's <see cref="PredictiveRoot"/>, 0 for none.</param>
    /// <param name="predictive">The mask of lanes with the predictive control.</param>
    /// <param name="root">This step's <see cref="PredictiveRoot"/> in the predictive lanes, else 0: the next step's <paramref name="rootPrevious"/>.</param>
    /// <returns>The factor.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static T AcceptedGrowth<T>(T err, T h, T hPrevious, T rootPrevious, T predictive, out T root)
        where T : struct, ILanes<T>
    {
        T needed = T.Greater(err, T.Create(FullGrowthError)) & T.Less(err, T.Create(NoGrowthError));
        T inRange = predictive & T.LessOrEqual(T.Create(DetMath.FixedRootLeast), err) & T.LessOrEqual(err, T.Create(DetMath.FixedRootMost));
        T rooted = needed | inRange;

        // The lanes not rooted take the root of 1, to stay in its range; none reads it.
        T r = T.All(~rooted) ? T.Create(0) : DetMath.InverseFifthRootFixed(T.Select(rooted, err, T.Create(1)));
        root = T.Select(inRange, r, T.Create(0));
        return PredictiveGrowth(Growth(err, T.Create(Safety) * r), h, hPrevious, root, rootPrevious, predictive);
    }

    /// <summary>
    /// The step a rejected trial of error norm <paramref name="err"/> retries with: h Safety / err^(1/4), shrunk by at
    /// most <see cref="MaxShrink"/>, and by that where the error is not finite (a stage left the domain). From basic
    /// operations only, so step sequences are the same on every machine.
    /// </summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static T Retry<T>(T h, T err)
        where T : struct, ILanes<T>
    {
        T finite = T.Less(T.Abs(err), T.Create(double.PositiveInfinity));
        T shrink = T.Select(finite, T.Create(Safety) / T.Sqrt(T.Sqrt(err)), T.Create(MaxShrink));
        return h * T.Max(T.Create(MaxShrink), shrink);
    }

    /// <summary>The least an accepted step may shrink to by <see cref="PredictiveGrowth"/>.</summary>
    public const double MinPredictiveGrowth = 0.2;

    /// <summary>
    /// err^(-1/5) as <see cref="PredictiveGrowth"/> takes it: the fixed root (<see cref="DetMath.InverseFifthRootFixed(double)"/>,
    /// the same bits as <see cref="Growth(double)"/>'s) where its range holds err, else 0 (no root: the cap is left out).
    /// </summary>
    /// <param name="err">An accepted step's error norm.</param>
    /// <returns>err^(-1/5), or 0.</returns>
    public static double PredictiveRoot(double err) =>
        err >= DetMath.FixedRootLeast && err <= DetMath.FixedRootMost ? DetMath.InverseFifthRootFixed(err) : 0;

    /// <summary>
    /// <see cref="Growth(double)"/>'s factor capped by the error's trend (Gustafsson's predictive control, Hairer and
    /// Wanner, Solving ODE II, IV.8): Safety (h_n / h_n-1) err_n^(-1/5) (err_n-1 / err_n)^(1/5), at least
    /// <see cref="MinPredictiveGrowth"/>. Where the error per unit step grows along a ray (a sky ray falling toward its
    /// periapsis: it doubles from one step to the next), the plain factor proposes a step just too long, and one trial
    /// in four was rejected.
    /// </summary>
    /// <remarks>
    /// The cap is Safety h_n r_n² / (h_n-1 r_n-1) with r = err^(-1/5) (<see cref="PredictiveRoot"/>), the roots each
    /// step takes anyway: one division and no root of its own.
    /// </remarks>
    /// <param name="growth">The plain factor.</param>
    /// <param name="h">The accepted step.</param>
    /// <param name="hPrevious">The accepted step before it, 0 for none.</param>
    /// <param name="root">Its error norm's <see cref="PredictiveRoot"/>.</param>
    /// <param name="rootPrevious">That of the step before, 0 for none.</param>
    /// <returns>The factor.</returns>
    public static double PredictiveGrowth(double growth, double h, double hPrevious, double root, double rootPrevious) =>
        PredictiveGrowth<Lane1>(growth, h, hPrevious, root, rootPrevious, Lane1.Mask(true)).Value;

    /// <summary><see cref="PredictiveGrowth(double, double, double, double, double)"/> in the lanes of <paramref name="enabled"/>.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static T PredictiveGrowth<T>(T growth, T h, T hPrevious, T root, T rootPrevious, T enabled)
        where T : struct, ILanes<T>
    {
        T zero = T.Create(0);
        T predicting = enabled & T.Greater(hPrevious, zero) & T.Greater(root, zero) & T.Greater(rootPrevious, zero);
        if (T.All(~predicting))
        {
            return growth;
        }

        T predicted = (T.Create(Safety) * (h * (root * root))) / (hPrevious * rootPrevious);
        return T.Select(predicting, T.Max(T.Create(MinPredictiveGrowth), T.Min(growth, predicted)), growth);
    }

    /// <summary>Whether <see cref="Growth(double)"/> needs the root for this error norm (the clamp does not decide).</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <returns>True strictly between <see cref="FullGrowthError"/> and <see cref="NoGrowthError"/>.</returns>
    public static bool RootNeeded(double err) => err > FullGrowthError && err < NoGrowthError;
}
