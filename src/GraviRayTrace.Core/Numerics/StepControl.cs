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

    /// <summary>Whether <see cref="Growth(double)"/> needs the root for this error norm (the clamp does not decide).</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <returns>True strictly between <see cref="FullGrowthError"/> and <see cref="NoGrowthError"/>.</returns>
    public static bool RootNeeded(double err) => err > FullGrowthError && err < NoGrowthError;
}
