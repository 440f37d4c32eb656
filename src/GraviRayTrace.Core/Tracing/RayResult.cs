namespace GraviRayTrace.Tracing;

/// <summary>How a ray ended.</summary>
public enum RayOutcome
{
    /// <summary>The step budget ran out, or the step size underflowed: counted, never guessed.</summary>
    Undetermined = 0,

    /// <summary>The ray fell into the hole (reached r+ (1 + margin)).</summary>
    Horizon = 1,

    /// <summary>The ray reached infinity (u = 1/r = 0).</summary>
    Escaped = 2,

    /// <summary>The ray crossed the equator inside the disc.</summary>
    Disc = 3,
}

/// <summary>Why a ray is undetermined.</summary>
public enum UndeterminedReason
{
    /// <summary>Not undetermined.</summary>
    None = 0,

    /// <summary>The step budget ran out.</summary>
    StepBudget = 1,

    /// <summary>The step control needed a step below the minimum.</summary>
    StepUnderflow = 2,
}

/// <summary>The end of one ray.</summary>
/// <param name="Outcome">How it ended.</param>
/// <param name="Theta">Escaped: asymptotic polar angle in [0, pi]; disc: pi/2; else NaN.</param>
/// <param name="Phi">Escaped: asymptotic total unwrapped azimuth change; disc: azimuth at the hit; else NaN.</param>
/// <param name="R">Disc: the hit radius; else NaN.</param>
/// <param name="Crossings">Equator crossings before the end, not counting a disc hit itself.</param>
/// <param name="Steps">Accepted integration steps (including the short steps that land on events).</param>
/// <param name="RejectedSteps">Trial steps rejected by the error test or the domain check.</param>
/// <param name="RhsEvaluations">Right-hand-side evaluations.</param>
/// <param name="Drift">
/// The largest violation of the separated first integrals, p_u^2 = U(u) (the null condition) and
/// p_theta^2 = Theta(theta) (Carter's constant), that any step made before the tracer restored them.
/// L and Q are exact parameters of the equations, so this is the whole of the conserved-quantity error.
/// </param>
/// <param name="MinoTime">Mino time elapsed.</param>
/// <param name="Reason">Why the ray is undetermined, if it is.</param>
public readonly record struct RayResult(
    RayOutcome Outcome,
    double Theta,
    double Phi,
    double R,
    int Crossings,
    int Steps,
    int RejectedSteps,
    long RhsEvaluations,
    double Drift,
    double MinoTime,
    UndeterminedReason Reason);
