namespace GraviRayTrace.Numerics;

/// <summary>
/// An autonomous first-order ODE system dy/dt = f(y) over a fixed-size state. Implementations are structs and
/// are passed to the integrator as generic type arguments (<c>where TSystem : struct, IOdeSystem&lt;TState&gt;</c>),
/// so the JIT specialises and inlines <see cref="Evaluate"/>: no interface dispatch, no boxing, no allocation.
/// </summary>
/// <remarks>
/// The state is a value type of exactly <see cref="Dimension"/> doubles (an <c>[InlineArray(N)]</c> struct), so
/// the dimension is a constant of the specialised code: element access with constant indices needs no bounds
/// check and every stage loop has a fixed trip count.
/// </remarks>
/// <typeparam name="TState">The state: <see cref="Dimension"/> doubles laid out contiguously.</typeparam>
public interface IOdeSystem<TState>
    where TState : struct
{
    /// <summary>Gets the number of state components (the size of <typeparamref name="TState"/> in doubles).</summary>
    static abstract int Dimension { get; }

    /// <summary>
    /// Gets how many leading components <see cref="Evaluate"/> reads (the rest, an angle integrated alongside, are
    /// outputs only): a step forms its stages' inputs for these alone. By default (int.MaxValue) all of them.
    /// </summary>
    static virtual int Inputs => int.MaxValue;

    /// <summary>Writes f(y) into <paramref name="dydt"/>. Must not allocate.</summary>
    /// <param name="y">The state.</param>
    /// <param name="dydt">The derivative.</param>
    void Evaluate(in TState y, ref TState dydt);

    /// <summary>
    /// Moves an accepted state back onto the system's known invariant manifold (for example a first
    /// integral that holds exactly), as in the projection methods of Hairer, Lubich and Wanner,
    /// Geometric Numerical Integration, IV.4. The projection must change the state by no more than the
    /// local error, so the method's order is kept. A system without invariants does nothing.
    /// </summary>
    /// <param name="y">The state to correct in place.</param>
    /// <returns>The size of the violation that was corrected (0 for a system without invariants).</returns>
    double Project(ref TState y);

    /// <summary>
    /// The threshold of component <paramref name="index"/> in the error norm: its error is judged relative to the
    /// largest of |y_i|, |y_new,i| and this, as RKSUITE's THRES (Brankin, Gladwell and Shampine 1991), so that a
    /// component passing through zero is held to the size it has along the solution rather than to the absolute
    /// tolerance alone. 0 for none.
    /// </summary>
    /// <param name="index">The component, 0 to Dimension - 1.</param>
    /// <returns>The threshold, &gt;= 0.</returns>
    double Threshold(int index);
}
