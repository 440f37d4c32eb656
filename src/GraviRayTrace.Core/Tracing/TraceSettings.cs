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

    /// <summary>Gets the default settings.</summary>
    public static TraceSettings Default => new(DefaultTolerance, DefaultMaxSteps, DefaultHorizonMargin);

    /// <summary>The same settings with another tolerance.</summary>
    /// <param name="tolerance">The tolerance, or null to keep this one.</param>
    /// <returns>The settings.</returns>
    public TraceSettings WithTolerance(double? tolerance) => tolerance is double t ? this with { Tolerance = t } : this;

    /// <summary>The one range check of a tolerance, wherever it comes from.</summary>
    /// <param name="tolerance">The tolerance.</param>
    /// <returns>Null when valid, else the message.</returns>
    public static string? CheckTolerance(double tolerance) =>
        tolerance >= MinTolerance && tolerance <= MaxTolerance ? null : FormattableString.Invariant($"tolerance must be in [{MinTolerance:R}, {MaxTolerance:R}]");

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

        if (!(HorizonMargin > 0 && HorizonMargin < 1))
        {
            throw new ArgumentOutOfRangeException(nameof(HorizonMargin), HorizonMargin, "must be in (0, 1)");
        }
    }
}
