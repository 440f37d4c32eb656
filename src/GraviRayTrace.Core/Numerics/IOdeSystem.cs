using System;

namespace GraviRayTrace.Numerics;

/// <summary>
/// An autonomous first-order ODE system dy/dt = f(y). Implementations are structs and are passed
/// to the integrator as a generic type argument (<c>where TSystem : struct, IOdeSystem</c>), so the
/// JIT specialises and inlines <see cref="Evaluate"/>: no interface dispatch, no boxing, no allocation.
/// </summary>
public interface IOdeSystem
{
    /// <summary>Gets the number of state components.</summary>
    int Dimension { get; }

    /// <summary>Writes f(y) into <paramref name="dydt"/>. Must not allocate and must not keep the spans.</summary>
    /// <param name="y">The state, of length <see cref="Dimension"/>.</param>
    /// <param name="dydt">The derivative, of length <see cref="Dimension"/>.</param>
    void Evaluate(ReadOnlySpan<double> y, Span<double> dydt);

    /// <summary>
    /// Moves an accepted state back onto the system's known invariant manifold (for example a first
    /// integral that holds exactly), as in the projection methods of Hairer, Lubich and Wanner,
    /// Geometric Numerical Integration, IV.4. The projection must change the state by no more than the
    /// local error, so the method's order is kept. A system without invariants does nothing.
    /// </summary>
    /// <param name="y">The state to correct in place.</param>
    /// <returns>The size of the violation that was corrected (0 for a system without invariants).</returns>
    double Project(Span<double> y);
}
