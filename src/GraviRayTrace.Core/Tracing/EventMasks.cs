using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Tracing;

/// <summary>
/// The one event predicate: what a step from u0 to (u1, χ1) crosses, from the coordinates alone (cheap), as masks of
/// any width. The scalar tracer reads it on one lane (<see cref="EventFlags"/>, then locates what it flags); the packet
/// tracer on sixteen, to hand a lane that meets an event to the scalar code. So a packet flags exactly what one ray at
/// a time flags: an event added here reaches both.
/// </summary>
/// <typeparam name="T">The lanes.</typeparam>
internal readonly struct EventMasks<T>
    where T : struct, ILanes<T>
{
    /// <summary>Escape: u reaches 0 (infinity).</summary>
    public readonly T Escape;

    /// <summary>The horizon event's u (<see cref="TraceBounds.HorizonU"/>) reached.</summary>
    public readonly T Horizon;

    /// <summary>The equator (χ = π/2) reached, by a ray not in the equatorial plane.</summary>
    public readonly T Equator;

    /// <summary>The pole (χ = 0) passed, by a ray through the poles (λ = 0).</summary>
    public readonly T Pole;

    /// <summary>The disc's outer edge crossed inward, by a ray in the equatorial plane.</summary>
    public readonly T OuterEdge;

    /// <summary>The disc's inner edge crossed outward, by a ray in the equatorial plane.</summary>
    public readonly T InnerEdge;

    /// <summary>Tests a step.</summary>
    /// <param name="u0">u at the step's start.</param>
    /// <param name="u1">u at its end.</param>
    /// <param name="chi1">χ at its end.</param>
    /// <param name="uHorizon">The ray's horizon u.</param>
    /// <param name="notEquatorial">The mask of rays that cross the equator (not in its plane).</param>
    /// <param name="throughPoles">The mask of rays through the poles.</param>
    /// <param name="discEdges">The mask of rays in the equatorial plane of a frame with a disc.</param>
    /// <param name="uOuter">1 / the disc's outer radius.</param>
    /// <param name="uInner">1 / its inner radius.</param>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public EventMasks(T u0, T u1, T chi1, T uHorizon, T notEquatorial, T throughPoles, T discEdges, T uOuter, T uInner)
    {
        Escape = T.LessOrEqual(u1, T.Create(0));
        Horizon = T.LessOrEqual(uHorizon, u1);
        Equator = notEquatorial & T.LessOrEqual(T.Create(RayTracer.HalfPi), chi1);
        Pole = throughPoles & T.Less(chi1, T.Create(0));
        OuterEdge = discEdges & T.Less(u0, uOuter) & T.LessOrEqual(uOuter, u1);
        InnerEdge = discEdges & T.Greater(u0, uInner) & T.LessOrEqual(u1, uInner);
    }

    /// <summary>Gets the mask of lanes with any event.</summary>
    public T Any
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => Escape | Horizon | Equator | Pole | OuterEdge | InnerEdge;
    }

    /// <summary>
    /// The mask of trial steps that jumped past a polar turning point (χ below 0 for a ray with λ != 0, which turns
    /// before the pole): the step control retries them shorter (<c>Advance</c>).
    /// </summary>
    /// <param name="chi1">χ at the step's end.</param>
    /// <param name="throughPoles">The mask of rays through the poles.</param>
    /// <returns>The mask.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static T SkippedTurn(T chi1, T throughPoles) => T.Less(chi1, T.Create(0)) & ~throughPoles;
}

/// <summary>
/// <see cref="EventMasks{T}"/> of one ray, with the targets its search solves for: what <see cref="RayTracer.FirstEvent"/>
/// locates.
/// </summary>
internal readonly struct EventFlags
{
    public readonly double UOuter, UInner, UHorizon;
    private readonly double _u0, _u1, _chi1;
    private readonly Lane1 _notEquatorial, _throughPoles, _discEdges;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public EventFlags(double u0, double u1, double chi1, in RayProgress ray, in TraceBounds bounds)
    {
        UHorizon = ray.UHorizon;
        UOuter = bounds.UOuter;
        UInner = bounds.UInner;
        _u0 = u0;
        _u1 = u1;
        _chi1 = chi1;
        _notEquatorial = Lane1.Mask(!ray.Equatorial);
        _throughPoles = Lane1.Mask(ray.ThroughPoles);
        _discEdges = Lane1.Mask(ray.Equatorial && bounds.HasDisc);
    }

    /// <summary>Gets a value indicating whether the step meets any event.</summary>
    public bool Any
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => Lane1.IsSet(Masks.Any);
    }

    /// <summary>Gets the flagged candidates as bits, bit i for <see cref="RayTracer.Candidate"/>'s index i.</summary>
    public uint Candidates
    {
        get
        {
            EventMasks<Lane1> m = Masks;
            return Lane1.Bits(m.Escape) | (Lane1.Bits(m.Horizon) << 1) | (Lane1.Bits(m.Equator) << 2) | (Lane1.Bits(m.Pole) << 3)
                | (Lane1.Bits(m.OuterEdge) << 4) | (Lane1.Bits(m.InnerEdge) << 5);
        }
    }

    private EventMasks<Lane1> Masks
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => new(_u0, _u1, _chi1, UHorizon, _notEquatorial, _throughPoles, _discEdges, UOuter, UInner);
    }
}
