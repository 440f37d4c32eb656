using System;
using System.Collections.Generic;
using System.Globalization;
using System.Linq;
using System.Text;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Reports;

/// <summary>A traced ray of a fan, projected onto the x-z plane through the spin axis and the camera.</summary>
/// <param name="Beta">Its image-plane beta.</param>
/// <param name="Result">How it ended.</param>
/// <param name="Points">Its points: (mino, r, theta, phi, x, z).</param>
public sealed record FanRay(double Beta, RayResult Result, IReadOnlyList<(double Mino, double R, double Theta, double Phi, double X, double Z)> Points);

/// <summary>Settings of a ray fan.</summary>
/// <param name="Spin">a.</param>
/// <param name="Distance">The camera's r.</param>
/// <param name="Inclination">The camera's polar angle, degrees.</param>
/// <param name="Rays">Rays in the fan.</param>
/// <param name="BetaMax">The fan spans beta in [-BetaMax, BetaMax].</param>
/// <param name="DiscInner">Disc inner radius (null: prograde ISCO), or no disc when <paramref name="DiscOuter"/> is null.</param>
/// <param name="DiscOuter">Disc outer radius, null for none.</param>
public sealed record RayFanSettings(double Spin = 0.9, double Distance = 30, double Inclination = 80, int Rays = 25, double BetaMax = 12, double? DiscInner = null, double? DiscOuter = 20);

/// <summary>
/// The 2015 article's ray diagrams: a fan of rays in the plane through the spin axis and the camera (alpha = 0, so
/// lambda = 0 and each ray stays in that meridian but for frame dragging, whose sideways drift the projection
/// x = sqrt(r^2 + a^2) sin(theta) cos(phi), z = r cos(theta) leaves out).
/// </summary>
public static class RayFan
{
    /// <summary>Traces the fan.</summary>
    /// <param name="settings">The fan.</param>
    /// <returns>The rays.</returns>
    public static IReadOnlyList<FanRay> Trace(RayFanSettings settings)
    {
        ArgumentNullException.ThrowIfNull(settings);
        var rays = new List<FanRay>();
        for (int i = 0; i < settings.Rays; i++)
        {
            double beta = settings.Rays == 1 ? 0 : -settings.BetaMax + (2 * settings.BetaMax * i / (settings.Rays - 1));
            var request = new RayRequest(settings.Spin, settings.Distance, settings.Inclination, 0, beta, settings.DiscOuter is null ? null : settings.DiscInner, settings.DiscOuter);
            if (request.Validate(TraceSettings.Default) is not null)
            {
                continue; // no photon at the camera with this beta (only very close cameras)
            }

            var recorder = new RayPathRecorder();
            RayResult result = RayTracer.Trace(request, TraceSettings.Default, ref recorder);
            double a2 = settings.Spin * settings.Spin;
            var points = recorder.Points.Where(p => double.IsFinite(p.R)).Select(p =>
            {
                (double sinTheta, double cosTheta) = DetMath.SinCos(p.Theta);
                (double _, double cosPhi) = DetMath.SinCos(p.Phi);
                return (p.MinoTime, p.R, p.Theta, p.Phi, Math.Sqrt((p.R * p.R) + a2) * sinTheta * cosPhi, p.R * cosTheta);
            }).ToList();
            rays.Add(new FanRay(beta, result, points));
        }

        return rays;
    }

    /// <summary>A closed curve r(theta) in the x-z plane (both halves), for the horizon, the ergosphere and photon orbits.</summary>
    /// <param name="spin">a.</param>
    /// <param name="radius">r as a function of theta.</param>
    /// <returns>Points of the curve.</returns>
    public static IReadOnlyList<(double X, double Z)> Curve(double spin, Func<double, double> radius)
    {
        ArgumentNullException.ThrowIfNull(radius);
        var points = new List<(double, double)>();
        for (int i = 0; i <= 360; i++)
        {
            double t = 2 * Math.PI * i / 360;
            double theta = t <= Math.PI ? t : (2 * Math.PI) - t;
            double side = t <= Math.PI ? 1 : -1;
            double r = radius(theta);
            points.Add((side * Math.Sqrt((r * r) + (spin * spin)) * Math.Sin(theta), r * Math.Cos(theta)));
        }

        return points;
    }

    /// <summary>The fan as CSV: ray, beta, outcome, mino, r, theta, phi, x, z.</summary>
    /// <param name="rays">The rays.</param>
    /// <returns>The text.</returns>
    public static string ToCsv(IReadOnlyList<FanRay> rays)
    {
        ArgumentNullException.ThrowIfNull(rays);
        var text = new StringBuilder("ray,beta,outcome,mino,r,theta,phi,x,z\n");
        for (int i = 0; i < rays.Count; i++)
        {
            foreach ((double mino, double r, double theta, double phi, double x, double z) in rays[i].Points)
            {
                text.Append(CultureInfo.InvariantCulture, $"{i},{rays[i].Beta:R},{RayJson.OutcomeName(rays[i].Result.Outcome)},{mino:R},{r:R},{theta:R},{phi:R},{x:R},{z:R}\n");
            }
        }

        return text.ToString();
    }

    /// <summary>The photon shell's equatorial bounds: the prograde and retrograde circular photon orbits.</summary>
    /// <param name="spin">a.</param>
    /// <returns>(inner, outer).</returns>
    public static (double Inner, double Outer) PhotonShell(double spin) => (Kerr.EquatorialPhotonOrbit(spin, true), Kerr.EquatorialPhotonOrbit(spin, false));
}
