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
}

/// <summary>Ignores every point.</summary>
public struct NoRayObserver : IRayObserver
{
    /// <inheritdoc />
    public readonly void OnPoint(double minoTime, double r, double theta, double phi)
    {
    }
}
