using System;

namespace GraviRayTrace.Tracing;

/// <summary>Integrator settings for tracing rays.</summary>
/// <param name="Tolerance">Absolute and relative tolerance of the step control (see <see cref="Numerics.StepControl"/>).</param>
/// <param name="MaxSteps">Step budget per ray; when it runs out the ray is <see cref="RayOutcome.Undetermined"/>.</param>
/// <param name="HorizonMargin">The ray ends as <see cref="RayOutcome.Horizon"/> at r = r+ (1 + HorizonMargin).</param>
public readonly record struct TraceSettings(double Tolerance, int MaxSteps, double HorizonMargin)
{
    /// <summary>The default tolerance.</summary>
    public const double DefaultTolerance = 1e-9;

    /// <summary>Smallest accepted tolerance.</summary>
    public const double MinTolerance = 1e-14;

    /// <summary>Largest accepted tolerance.</summary>
    public const double MaxTolerance = 1e-2;

    /// <summary>The default step budget.</summary>
    public const int DefaultMaxSteps = 20_000;

    /// <summary>
    /// The default horizon margin. No photon that reaches r+ (1 + 1e-6) from outside the photon shell can
    /// turn back: its radial potential has no root between r+ and the shell.
    /// </summary>
    public const double DefaultHorizonMargin = 1e-6;

    /// <summary>Smallest step in Mino time. The system is autonomous, so tiny steps lose no precision.</summary>
    public const double MinStep = 1e-18;

    /// <summary>Largest step in Mino time (a whole ray from infinity takes about pi / b).</summary>
    public const double MaxStep = 1.0;

    /// <summary>
    /// Gets the impact parameter, M, above which a ray's tolerance shrinks in proportion to it (see
    /// <see cref="ToleranceFor"/>); 0, the default, means every ray is traced at <see cref="Tolerance"/>. A wide ray's
    /// error grows with its impact parameter b = sqrt(lambda² + eta): its periapsis is near 1/b in u = 1/r, where the
    /// tolerance is absolute, so the step control holds u only to tolerance x b of itself (measured: a landing error of
    /// up to 0.28 b times the tolerance). The renderer sets it so that wide rays land as close as the rest.
    /// </summary>
    public double ImpactScale { get; init; }

    /// <summary>Gets the tightest tolerance <see cref="ImpactScale"/> may give a ray.</summary>
    public double ImpactFloor { get; init; }

    /// <summary>
    /// Gets the registers <see cref="RayTracer.TraceMany"/> traces rays in: null (the default) for the machine's
    /// (<see cref="RayTracer.MachineWidth"/>), or a width forced (in software where the machine lacks it), for tests of
    /// whole renders and benchmarks of every width. Results do not depend on it.
    /// </summary>
    public PacketWidth? Packets { get; init; }

    /// <summary>
    /// The tolerance a ray is traced with: <see cref="Tolerance"/>, or where <see cref="ImpactScale"/> is set and the
    /// ray's b is above it, Tolerance x ImpactScale / b, at least <see cref="ImpactFloor"/> (and never above Tolerance).
    /// </summary>
    /// <param name="start">The ray's start.</param>
    /// <returns>The tolerance.</returns>
    public double ToleranceFor(in RayStart start)
    {
        if (!(ImpactScale > 0))
        {
            return Tolerance;
        }

        double b2 = start.Constants.Lambda2 + start.Constants.Eta, scale2 = ImpactScale * ImpactScale;
        return b2 > scale2 ? Math.Min(Tolerance, Math.Max(ImpactFloor, Tolerance * ImpactScale / Math.Sqrt(b2))) : Tolerance;
    }

    /// <summary>Gets the default settings.</summary>
    public static TraceSettings Default => new(DefaultTolerance, DefaultMaxSteps, DefaultHorizonMargin);

    /// <summary>The same settings with another tolerance.</summary>
    /// <param name="tolerance">The tolerance, or null to keep this one.</param>
    /// <returns>The settings.</returns>
    /// <remarks>A given tolerance is every ray's: it clears <see cref="ImpactScale"/>.</remarks>
    public TraceSettings WithTolerance(double? tolerance) => tolerance is double t ? this with { Tolerance = t, ImpactScale = 0 } : this;

    /// <summary>The one range check of a tolerance, wherever it comes from.</summary>
    /// <param name="tolerance">The tolerance.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckTolerance(double tolerance) =>
        tolerance >= MinTolerance && tolerance <= MaxTolerance ? null : FormattableString.Invariant($"must be in [{MinTolerance:R}, {MaxTolerance:R}]");

    /// <summary>The one range check of a step budget.</summary>
    /// <param name="maxSteps">The budget.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckMaxSteps(int maxSteps) => maxSteps >= 1 ? null : "the step budget must be at least 1";

    /// <summary>Throws when a setting is out of range.</summary>
    public void Check()
    {
        if (CheckTolerance(Tolerance) is string toleranceError)
        {
            throw new ArgumentOutOfRangeException(nameof(Tolerance), Tolerance, toleranceError);
        }

        if (CheckMaxSteps(MaxSteps) is string stepsError)
        {
            throw new ArgumentOutOfRangeException(nameof(MaxSteps), MaxSteps, stepsError);
        }

        if (!(ImpactScale >= 0 && double.IsFinite(ImpactScale)) || !(ImpactFloor >= 0 && ImpactFloor <= Tolerance))
        {
            throw new ArgumentOutOfRangeException(nameof(ImpactScale), ImpactScale, "the impact scale must be finite and >= 0, its floor in [0, Tolerance]");
        }

        if (!(HorizonMargin > 0 && HorizonMargin < 1))
        {
            throw new ArgumentOutOfRangeException(nameof(HorizonMargin), HorizonMargin, "must be in (0, 1)");
        }
    }
}
