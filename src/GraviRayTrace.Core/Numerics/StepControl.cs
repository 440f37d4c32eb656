using System;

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

    /// <summary><see cref="Growth(double)"/> with Safety x err^(-1/5) taken already (by a packet, for its lanes).</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <param name="safetyTimesRoot">Safety x err^(-1/5); read only where <see cref="RootNeeded"/> is true.</param>
    /// <returns>From 1 to <see cref="MaxGrowth"/>.</returns>
    public static double Growth(double err, double safetyTimesRoot) =>
        err <= FullGrowthError ? MaxGrowth
        : err >= NoGrowthError ? 1.0
        : Math.Min(MaxGrowth, Math.Max(1.0, safetyTimesRoot));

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
    public static double PredictiveGrowth(double growth, double h, double hPrevious, double root, double rootPrevious)
    {
        if (!(hPrevious > 0) || !(root > 0) || !(rootPrevious > 0))
        {
            return growth;
        }

        double predicted = (Safety * (h * (root * root))) / (hPrevious * rootPrevious);
        return Math.Max(MinPredictiveGrowth, Math.Min(growth, predicted));
    }

    /// <summary>Whether <see cref="Growth(double)"/> needs the root for this error norm (the clamp does not decide).</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <returns>True strictly between <see cref="FullGrowthError"/> and <see cref="NoGrowthError"/>.</returns>
    public static bool RootNeeded(double err) => err > FullGrowthError && err < NoGrowthError;
}
