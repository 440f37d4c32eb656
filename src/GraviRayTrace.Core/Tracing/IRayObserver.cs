namespace GraviRayTrace.Tracing;

/// <summary>
/// Receives the points of a ray as it is traced (for path output). A struct type argument, so the
/// no-op <see cref="NoRayObserver"/> costs nothing in the hot loop.
/// </summary>
public interface IRayObserver
{
    /// <summary>A committed point of the ray.</summary>
    /// <param name="minoTime">Mino time since the observer.</param>
    /// <param name="r">Boyer-Lindquist r (infinity at escape).</param>
    /// <param name="theta">Polar angle in [0, pi].</param>
    /// <param name="phi">Total unwrapped azimuth.</param>
    void OnPoint(double minoTime, double r, double theta, double phi);

    /// <summary>The ray passed through the disc (only when the bounds make it translucent).</summary>
    /// <param name="r">Where it crossed.</param>
    /// <param name="phi">The total unwrapped azimuth there.</param>
    void OnDiscCrossing(double r, double phi);
}

/// <summary>Ignores every point.</summary>
public struct NoRayObserver : IRayObserver
{
    /// <inheritdoc />
    public readonly void OnPoint(double minoTime, double r, double theta, double phi)
    {
    }

    /// <inheritdoc />
    public readonly void OnDiscCrossing(double r, double phi)
    {
    }
}

/// <summary>
/// The first <see cref="Capacity"/> disc crossings of a ray through a translucent disc, nearest the camera first,
/// held in place (no allocation). Later crossings lie behind these and are dropped; <see cref="Dropped"/> counts them.
/// </summary>
public struct DiscCrossings : IRayObserver
{
    /// <summary>The most crossings kept: each is in front of the next, and past a few they add nothing visible.</summary>
    public const int Capacity = 4;

    private Pair _r;
    private Pair _phi;

    /// <summary>Gets the crossings kept.</summary>
    public int Count { get; private set; }

    /// <summary>Gets the crossings beyond <see cref="Capacity"/>.</summary>
    public int Dropped { get; private set; }

    /// <summary>The radius of crossing <paramref name="i"/>.</summary>
    /// <param name="i">0 to Count - 1, nearest first.</param>
    /// <returns>r.</returns>
    public readonly double R(int i) => _r[i];

    /// <summary>The azimuth of crossing <paramref name="i"/>.</summary>
    /// <param name="i">0 to Count - 1, nearest first.</param>
    /// <returns>phi.</returns>
    public readonly double Phi(int i) => _phi[i];

    /// <inheritdoc />
    public readonly void OnPoint(double minoTime, double r, double theta, double phi)
    {
    }

    /// <inheritdoc />
    public void OnDiscCrossing(double r, double phi)
    {
        if (Count == Capacity)
        {
            Dropped++;
            return;
        }

        _r[Count] = r;
        _phi[Count] = phi;
        Count++;
    }

    [System.Runtime.CompilerServices.InlineArray(Capacity)]
    private struct Pair
    {
        private double _element;
    }
}
