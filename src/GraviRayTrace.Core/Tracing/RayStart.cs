using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// The start of one ray in the tracer's own terms: the photon's constants of motion and its initial state
/// [u, p_u, χ, p_χ, φ], with χ measured from the nearer pole. This is the physics-level input of
/// <see cref="RayTracer"/>; the camera makes it directly from its per-frame <see cref="ObserverPosition"/>.
/// </summary>
/// <param name="Constants">lambda and eta of the photon (E = 1).</param>
/// <param name="State">The initial state.</param>
/// <param name="South">The ray starts in the southern hemisphere (χ = π - θ).</param>
/// <param name="Equatorial">The ray lies in the equatorial plane for good (θ0 = 90°, β = 0).</param>
/// <param name="Distance">The observer's r, as given (u0 = 1/r).</param>
public readonly record struct RayStart(PhotonConstants Constants, KerrState State, bool South, bool Equatorial, double Distance);

/// <summary>
/// What ends a ray, the same for every ray of a frame and so made once per frame: the metric (with its horizon
/// and ISCOs), the radius at which a ray counts as fallen in, and the disc's edges.
/// </summary>
public readonly struct TraceBounds
{
    /// <summary>
    /// The one rule of a disc's edges, for every way a disc is given (a scene, a control file, a <c>trace</c> line): the
    /// inner radius below the outer (a disc of no width is no disc, and the inner edge's event could not be met).
    /// </summary>
    /// <param name="inner">The inner radius.</param>
    /// <param name="outer">The outer radius (may be infinite).</param>
    /// <returns>Null when the edges are valid, else what is wrong.</returns>
    public static string? CheckDisc(double inner, double outer) => inner < outer
        ? null
        : FormattableString.Invariant($"the disc's inner radius ({inner:R}) must be below its outer radius ({outer:R})");

    /// <summary>Creates the bounds.</summary>
    /// <param name="metric">The metric.</param>
    /// <param name="settings">The settings (for the horizon margin).</param>
    /// <param name="hasDisc">Whether there is a disc.</param>
    /// <param name="discInner">Its inner radius.</param>
    /// <param name="discOuter">Its outer radius (may be infinite).</param>
    /// <param name="translucent">Rays pass through the disc (each crossing reported to the observer) instead of ending there.</param>
    /// <param name="endWhenCaptured">
    /// End a ray as <see cref="RayOutcome.Horizon"/> as soon as it is proven to fall in without meeting the disc (the
    /// renderer's rule; see <see cref="CaptureRadius"/>), rather than at <see cref="StopRadius"/>.
    /// </param>
    public TraceBounds(in KerrMetric metric, in TraceSettings settings, bool hasDisc, double discInner, double discOuter, bool translucent = false, bool endWhenCaptured = false)
    {
        Translucent = hasDisc && translucent;
        Metric = metric;
        StopRadius = RayTracer.StopRadius(metric, settings);
        UStop = 1 / StopRadius;
        HasDisc = hasDisc;
        DiscInner = discInner;
        DiscOuter = discOuter;
        UInner = 1 / discInner;
        UOuter = 1 / discOuter;

        // Inside the disc's inner edge a ray that only falls cannot meet the disc. Without a disc any radius inside the
        // observer would do (the proof is the potential's alone); 4 M is at or outside every circular photon orbit of Kerr.
        double capture = hasDisc ? discInner : 4;
        CaptureRadius = endWhenCaptured && capture > StopRadius ? capture : 0;
    }

    /// <summary>Gets the metric.</summary>
    public KerrMetric Metric { get; }

    /// <summary>Gets r+ (1 + margin), where a ray counts as fallen in.</summary>
    public double StopRadius { get; }

    /// <summary>Gets 1 / <see cref="StopRadius"/>.</summary>
    public double UStop { get; }

    /// <summary>
    /// Gets the radius, 0 when off, below which a ray whose radial potential has no root down to
    /// <see cref="StopRadius"/> is ended as fallen in: it passes this radius moving inward (it starts outside it), so it
    /// can only go on inward to the horizon, and it cannot meet the disc (this radius is no further out than the disc's
    /// inner edge). Its outcome is the same as at <see cref="StopRadius"/>; its counts (steps, crossings) stop here.
    /// </summary>
    /// <remarks>
    /// The last stretch is the dearest part of a falling ray in Boyer-Lindquist coordinates: φ winds without bound as
    /// Δ → 0, so the step control on φ shrinks the steps toward the horizon.
    /// </remarks>
    public double CaptureRadius { get; }

    /// <summary>
    /// 1 / r at which a ray of these constants, from an observer at <paramref name="distance"/>, ends as fallen in:
    /// 1 / <see cref="CaptureRadius"/> when that is on, inside the observer, and the ray is proven not to turn between
    /// it and <see cref="StopRadius"/>; else <see cref="UStop"/>.
    /// </summary>
    /// <param name="constants">The ray's constants.</param>
    /// <param name="distance">The observer's r.</param>
    /// <returns>The u of the ray's horizon event.</returns>
    public double HorizonU(in PhotonConstants constants, double distance) =>
        CaptureRadius > 0 && CaptureRadius < distance && constants.RadialPotentialPositive(1 / CaptureRadius, UStop) ? 1 / CaptureRadius : UStop;

    /// <summary>Gets a value indicating whether there is a disc.</summary>
    public bool HasDisc { get; }

    /// <summary>Gets a value indicating whether rays pass through the disc rather than end on it.</summary>
    public bool Translucent { get; }

    /// <summary>Gets the disc's inner radius.</summary>
    public double DiscInner { get; }

    /// <summary>Gets the disc's outer radius.</summary>
    public double DiscOuter { get; }

    /// <summary>Gets 1 / <see cref="DiscInner"/>: the inner edge's u, the disc-edge event's target (divided once a frame).</summary>
    public double UInner { get; }

    /// <summary>Gets 1 / <see cref="DiscOuter"/>: the outer edge's u.</summary>
    public double UOuter { get; }

    /// <summary>Whether a radius lies on the disc.</summary>
    /// <param name="r">The radius.</param>
    /// <returns>True between the edges (inclusive).</returns>
    public bool InDisc(double r) => r >= DiscInner && r <= DiscOuter;
}

/// <summary>
/// An observer's position, r0 and θ0 at φ0 = 0, with everything its rays share computed once: sin and cos of θ0,
/// the hemisphere, u0. <see cref="Launch"/> turns Bardeen image-plane coordinates into a <see cref="RayStart"/>.
/// </summary>
/// <remarks>
/// Conventions (Bardeen 1973): the ray is traced backward from the observer, so r decreases at the start
/// (p_u = +sqrt(U(u0))). θ decreases (toward the north pole) when β &gt; 0, increases when β &lt; 0,
/// and dθ = 0 when β = 0, since Θ(θ0) = β² exactly. An observer on the axis has
/// λ = 0 and Θ(θ0) = η + a² = α² + β²; its ray leaves the axis (β &lt;= 0 in the
/// north, the limit of β = 0 off the axis), or, for β &gt; 0, passes through the pole at once
/// (φ jumps by +π). An observer exactly in the equatorial plane starts in the hemisphere its ray moves into.
/// </remarks>
public readonly struct ObserverPosition
{
    private readonly double _sin0;
    private readonly double _cos0;
    private readonly double _chi0;
    private readonly double _u0;
    private readonly bool _south;
    private readonly bool _inPlane;

    /// <summary>Creates the observer.</summary>
    /// <param name="spin">a.</param>
    /// <param name="distance">r0.</param>
    /// <param name="inclinationDegrees">θ0 in degrees, 0 to 180.</param>
    public ObserverPosition(double spin, double distance, double inclinationDegrees)
    {
        Spin = spin;
        Distance = distance;
        InclinationDegrees = inclinationDegrees;
        _south = inclinationDegrees > 90;
        double chiDegrees = _south ? 180 - inclinationDegrees : inclinationDegrees;
        (_sin0, _cos0) = DetMath.SinCosPi(chiDegrees / 180);
        _inPlane = chiDegrees == 90;
        _chi0 = _inPlane ? Math.PI / 2 : chiDegrees * (Math.PI / 180);
        _u0 = 1 / distance;
    }

    /// <summary>Gets a.</summary>
    public double Spin { get; }

    /// <summary>Gets r0.</summary>
    public double Distance { get; }

    /// <summary>Gets θ0 in degrees.</summary>
    public double InclinationDegrees { get; }

    /// <summary>Gets sin θ0 (exactly 0 on the axis).</summary>
    public double SinTheta0 => _sin0;

    /// <summary>The photon constants of the ray through image-plane point (α, β).</summary>
    /// <param name="alpha">α, M.</param>
    /// <param name="beta">β, M.</param>
    /// <returns>λ and η.</returns>
    public PhotonConstants Constants(double alpha, double beta) =>
        PhotonConstants.FromImagePlane(Spin, _sin0, _cos0, alpha, beta);

    /// <summary>The start of the ray through image-plane point (α, β).</summary>
    /// <param name="alpha">α, M (positive toward +φ).</param>
    /// <param name="beta">β, M (positive toward the north pole).</param>
    /// <returns>The start.</returns>
    public RayStart Launch(double alpha, double beta)
    {
        // cos^2 is all the constants need, so the hemisphere does not enter here.
        PhotonConstants constants = Constants(alpha, beta);
        KerrState y = default;
        y[KerrPhotonSystem.U] = _u0;
        y[KerrPhotonSystem.PU] = Math.Sqrt(Math.Max(0, constants.RadialPotential(_u0)));

        if (_inPlane)
        {
            // In the plane: start in the hemisphere the ray moves into (beta < 0 moves south), toward its pole.
            y[KerrPhotonSystem.Chi] = _chi0;
            y[KerrPhotonSystem.PChi] = -Math.Abs(beta);
            return new RayStart(constants, y, beta < 0, beta == 0, Distance);
        }

        if (_sin0 == 0)
        {
            // On the axis lambda = 0 and Theta = eta + a^2; a ray toward the pole passes it immediately.
            bool throughPole = _south ? beta < 0 : beta > 0;
            y[KerrPhotonSystem.Chi] = 0;
            y[KerrPhotonSystem.PChi] = Math.Sqrt(constants.Eta + (Spin * Spin));
            y[KerrPhotonSystem.Phi] = throughPole ? Math.PI : 0;
            return new RayStart(constants, y, _south, false, Distance);
        }

        bool towardPole = _south ? beta < 0 : beta > 0;
        y[KerrPhotonSystem.Chi] = _chi0;
        y[KerrPhotonSystem.PChi] = towardPole ? -Math.Abs(beta) : Math.Abs(beta);
        return new RayStart(constants, y, _south, false, Distance);
    }
}
