using System;
using System.Collections.Generic;
using System.Globalization;
using System.Text;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Tracing;

/// <summary>One recorded point of a ray.</summary>
/// <param name="MinoTime">Mino time since the observer.</param>
/// <param name="R">Boyer-Lindquist r.</param>
/// <param name="Theta">Polar angle.</param>
/// <param name="Phi">Unwrapped azimuth.</param>
public readonly record struct RayPoint(double MinoTime, double R, double Theta, double Phi);

/// <summary>
/// Records a ray's committed points for plotting (diagnostics only: it allocates, so the renderer
/// never uses it).
/// </summary>
public struct RayPathRecorder : IRayObserver
{
    private List<RayPoint>? _points;

    /// <summary>Gets the points recorded so far.</summary>
    public readonly IReadOnlyList<RayPoint> Points => (IReadOnlyList<RayPoint>?)_points ?? Array.Empty<RayPoint>();

    /// <inheritdoc />
    public void OnPoint(double minoTime, double r, double theta, double phi)
    {
        _points ??= new List<RayPoint>();
        _points.Add(new RayPoint(minoTime, r, theta, phi));
    }

    /// <inheritdoc />
    public readonly void OnDiscCrossing(double r, double phi)
    {
    }

    /// <summary>
    /// The points as CSV: mino, r, theta, phi, x, y, z with x = sqrt(r^2 + a^2) sin theta cos phi,
    /// y = sqrt(r^2 + a^2) sin theta sin phi, z = r cos theta (the Kerr-Schild Cartesian form of
    /// Boyer-Lindquist coordinates). The point at infinity of an escaping ray is left out.
    /// </summary>
    /// <param name="spin">a, for the Cartesian map.</param>
    /// <returns>The CSV text with a header line.</returns>
    public readonly string ToCsv(double spin)
    {
        var text = new StringBuilder("mino,r,theta,phi,x,y,z\n");
        foreach (RayPoint p in Points)
        {
            if (!double.IsFinite(p.R))
            {
                continue;
            }

            double rho = Math.Sqrt((p.R * p.R) + (spin * spin));
            (double sinTheta, double cosTheta) = DetMath.SinCos(p.Theta);
            (double sinPhi, double cosPhi) = DetMath.SinCos(p.Phi);
            double x = rho * sinTheta * cosPhi;
            double y = rho * sinTheta * sinPhi;
            double z = p.R * cosTheta;
            text.Append(CultureInfo.InvariantCulture, $"{p.MinoTime:R},{p.R:R},{p.Theta:R},{p.Phi:R},{x:R},{y:R},{z:R}\n");
        }

        return text.ToString();
    }
}
