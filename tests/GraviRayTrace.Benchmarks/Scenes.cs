using System;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>The fixed rays and batches the benchmarks measure.</summary>
public static class Scenes
{
    /// <summary>
    /// The throughput scene: spin 0.9, r0 = 1000, inclination 80, disc 0..20, a 100 x 100 grid of
    /// pixel centres over +-12 M.
    /// </summary>
    public static RayRequest[] Batch(int n = 100) => Cli.Reports.AccuracyBench.Generic(n);

    /// <summary>An ordinary ray: lensed once, then to infinity.</summary>
    public static RayRequest Generic => new(0.9, 1000, 80, 8, 3, 0, 20);

    /// <summary>A ray 1e-7 (relative) outside Bardeen's curve: it winds round the photon shell.</summary>
    public static RayRequest NearCritical
    {
        get
        {
            double a = 0.9, theta0 = 80 * Math.PI / 180;
            (double lambda, double eta) = Kerr.CriticalConstants(a, 2.9);
            double s = Math.Sin(theta0), c = Math.Cos(theta0);
            double alpha = -lambda / s;
            double beta = Math.Sqrt(eta + (a * a * c * c) - (lambda * lambda * c * c / (s * s)));
            return new RayRequest(a, 1000, 80, alpha * (1 + 1e-7), beta * (1 + 1e-7), null, null);
        }
    }

    /// <summary>A ray with lambda = 0 over the north pole (the phi jump and the polar reflection).</summary>
    public static RayRequest Polar => new(0.9, 1000, 80, 0, 30, 0, 20);
}
