using System;
using System.Runtime.CompilerServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Settings of the adaptive step-size controller.
/// </summary>
/// <remarks>
/// Error norm: the maximum over components i of |e_i| / (Absolute + Relative * max(|y_i|, |y_new,i|)),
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
    /// The least an accepted step's successor may be, as a fraction of it: a guard only, since with errors of at most
    /// 1 and previous errors of at least <see cref="PreviousErrorFloor"/> the factor is at least 0.9 x 1e-4^(1/16) = 0.506.
    /// </summary>
    public const double MinGrowth = 0.2;

    /// <summary>The previous error a ray's first step is judged against, and the floor of every previous error.</summary>
    public const double PreviousErrorFloor = 1e-4;

    /// <summary>Error norms below this count as this (an exact step would otherwise ask for an infinite one).</summary>
    public const double ErrorFloor = 1e-10;

    /// <summary>
    /// The PI controller's unclamped factor for an accepted step: Safety x err^(-3/16) x previous^(1/16), that is
    /// Safety / (err^3 / previous)^(1/16), taken by four square roots.
    /// </summary>
    /// <remarks>
    /// <para>A PI controller (K. Gustafsson, ACM TOMS 17 (1991) 533; Hairer and Wanner, Solving ODE II, IV.2) weighs
    /// the error's trend as well as its size: where the error grows along the ray (a photon nearing its periapsis),
    /// the plain factor Safety x err^(-1/5) grew each step just past what the next could pass, and about a third of a
    /// sky ray's trial steps were rejected.</para>
    /// <para>The exponents 3/16 and 1/16 lie between Hairer's DOPRI5 (0.17, 0.04) and Gustafsson's (0.14, 0.08)
    /// for a fifth-order error estimate. In sixteenths the factor is four square roots, which IEEE 754 rounds
    /// correctly on every machine and in every register width, so step sequences are the same everywhere, and cheaper
    /// than a Newton root. Measured on rays of the 2015 path: 5 to 7 % fewer right-hand sides than the plain factor,
    /// with smaller landing errors (median 0.67 against 0.98 times the tolerance).</para>
    /// </remarks>
    /// <param name="err">The accepted step's error norm (0 to 1).</param>
    /// <param name="previous">The previous accepted step's, from <see cref="PreviousError"/>.</param>
    /// <returns>The factor before its clamp (<see cref="Growth(double, bool)"/>).</returns>
    public static double Factor(double err, double previous)
    {
        double e = Math.Max(err, ErrorFloor);
        return Safety / Math.Sqrt(Math.Sqrt(Math.Sqrt(Math.Sqrt((e * e * e) / previous))));
    }

    /// <summary><see cref="Factor(double, double)"/> per lane, bit for bit (the same operations in the same order).</summary>
    /// <typeparam name="TLanes">The register width.</typeparam>
    /// <param name="err">The steps' error norms (NaN lanes give NaN; they are rejected steps, whose factor is unused).</param>
    /// <param name="previous">The previous accepted steps' errors.</param>
    /// <returns>The factors.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static TLanes Factor<TLanes>(TLanes err, TLanes previous)
        where TLanes : struct, ILanes<TLanes>
    {
        TLanes e = TLanes.Max(err, TLanes.Create(ErrorFloor));
        return TLanes.Create(Safety) / TLanes.Sqrt(TLanes.Sqrt(TLanes.Sqrt(TLanes.Sqrt((e * e * e) / previous))));
    }

    /// <summary>
    /// The factor an accepted step grows by: <see cref="Factor"/> kept within <see cref="MinGrowth"/> to
    /// <see cref="MaxGrowth"/>, and at most 1 right after a rejection (the rejected size is known to fail).
    /// </summary>
    /// <param name="factor">The step's <see cref="Factor"/> (a packet takes it for all its lanes at once).</param>
    /// <param name="afterRejection">Whether this step's own first try was rejected.</param>
    /// <returns>From <see cref="MinGrowth"/> to <see cref="MaxGrowth"/>.</returns>
    public static double Growth(double factor, bool afterRejection) =>
        Math.Min(afterRejection ? 1.0 : MaxGrowth, Math.Max(MinGrowth, factor));

    /// <summary>What an accepted step's error is remembered as, for the next step's <see cref="Factor"/>.</summary>
    /// <param name="err">The accepted step's error norm.</param>
    /// <returns>err, at least <see cref="PreviousErrorFloor"/>.</returns>
    public static double PreviousError(double err) => Math.Max(err, PreviousErrorFloor);
}
