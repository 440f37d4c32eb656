using System.Runtime.CompilerServices;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>A double for every lane of a packet.</summary>
[InlineArray(LaneBits.Count)]
internal struct LaneDoubles
{
    private double _element;
}

/// <summary>One component of the state for every lane.</summary>
[InlineArray(KerrPhotonSystem.StateSize)]
internal struct LaneState
{
    private LaneDoubles _component;
}

/// <summary>The stage derivatives k2 to k6 of a Cash-Karp step, for every lane (k1 is the state's derivative).</summary>
[InlineArray(5)]
internal struct LaneStages
{
    private LaneState _stage;
}

/// <summary>What the scalar tracer keeps for a ray, per lane.</summary>
internal struct LaneRay
{
    public int Ray;
    public RayProgress Progress;
    public PhotonConstants Constants;
    public double H;
    public double HTry;
    public double StepCap;
    public double HTaken;
    public LaneMode Mode;
    public bool Commit;
    public bool EventPending;

    // FirstEvent's progress through the flagged events: the trial step's end (every search starts from it), those
    // left to consider (EventFlags.Candidates' bits), the first found so far and whether the proposal holds its state.
    public EventFlags Flags;
    public KerrState Trial;
    public uint Candidates;
    public EventKind Kind;
    public double TEvent;
    public bool InProposal;

    // What the trial was aimed at (Aim), and what the trial that met the event was aimed at (None: not aimed), for
    // FirstEvent's AimedEvent.
    public EventKind AimedAt;
    public EventKind Aimed;

    // Locate's search for the event being located (it holds the step to try next).
    public EventKind Locating;
    public int X;
    public int P;
    public double Target;
    public EventSearch Search;
    public long Evaluations;
    public int Accepted;
    public int Rejected;
    public double MaxProjection;
}

/// <summary>Where a lane is in the scalar tracer's loop, that is, what its next packet step is for.</summary>
internal enum LaneMode
{
    /// <summary>At the top of the loop: the budget, then a new trial step.</summary>
    Idle,

    /// <summary>TryAdvance's trial (retried after a rejection).</summary>
    Trying,

    /// <summary>Locate's step to t, for the event being located.</summary>
    Locating,

    /// <summary>FirstEvent's result: the step to the first event, then its commit and the event.</summary>
    Final,
}

/// <summary>A <see cref="LaneRay"/> for every lane.</summary>
[InlineArray(LaneBits.Count)]
internal struct LaneRays
{
    private LaneRay _element;
}

/// <summary>The per-ray coefficients of the equations, per lane, as <see cref="PhotonCoefficients"/> derives them.</summary>
internal struct LaneConstants
{
    public LaneDoubles A;
    public LaneDoubles Lambda;
    public LaneDoubles ALambda;
    public LaneDoubles C1;
    public LaneDoubles C2;
    public LaneDoubles C3;
    public LaneDoubles A2;
    public LaneDoubles Lambda2;
    public LaneDoubles Eta;
    public LaneDoubles U2;
    public LaneDoubles U3;
    public LaneDoubles U4;
    public LaneDoubles PolarMomentumBound;
}

/// <summary>
/// The equations' constants as vectors, each loaded where it is used: a view of the packet's
/// <see cref="LaneConstants"/>, one reference wide (a struct of the vectors was zeroed and copied, a
/// kilobyte, at every step and commit).
/// </summary>
internal readonly ref struct VectorConstants<TLanes> : IPhotonCoefficients<TLanes>
    where TLanes : struct, ILanes<TLanes>
{
    private readonly ref LaneConstants _c;

    public VectorConstants(ref LaneConstants c)
    {
        _c = ref c;
    }

    public TLanes A
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.A[0]);
    }

    public TLanes Lambda
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.Lambda[0]);
    }

    public TLanes ALambda
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.ALambda[0]);
    }

    public TLanes C1
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.C1[0]);
    }

    public TLanes C2
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.C2[0]);
    }

    public TLanes C3
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.C3[0]);
    }

    public TLanes A2
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.A2[0]);
    }

    public TLanes Lambda2
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.Lambda2[0]);
    }

    public TLanes Eta
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.Eta[0]);
    }

    public TLanes U2
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.U2[0]);
    }

    public TLanes U3
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.U3[0]);
    }

    public TLanes U4
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => TLanes.Load(ref _c.U4[0]);
    }
}
