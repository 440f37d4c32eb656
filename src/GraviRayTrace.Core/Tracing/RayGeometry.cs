using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Spacetime;

namespace GraviRayTrace.Tracing;

/// <summary>
/// The start of a ray in the tracer's coordinates: constants of motion and the initial state
/// [u, p_u, χ, p_χ, φ] with χ measured from the nearer pole.
/// </summary>
/// <remarks>
/// Conventions (Bardeen 1973): the ray is traced backward from the observer, so r decreases at the start
/// (p_u = +sqrt(U(u0))). theta decreases (toward the north pole) when beta &gt; 0, increases when beta &lt; 0,
/// and dtheta = 0 when beta = 0, since Theta(theta0) = beta^2 exactly. An observer on the axis has
/// lambda = 0 and Theta(theta0) = eta + a^2 = alpha^2 + beta^2; its ray leaves the axis (beta &lt;= 0 in the
/// north, the limit of beta = 0 off the axis), or, for beta &gt; 0, passes through the pole at once
/// (phi jumps by +pi). An observer exactly in the equatorial plane starts in the hemisphere its ray moves into.
/// </remarks>
internal readonly struct RayGeometry
{
    private RayGeometry(PhotonConstants constants, double chi0, double pChi0, double phi0, bool south, bool equatorial)
    {
        Constants = constants;
        Chi0 = chi0;
        PChi0 = pChi0;
        Phi0 = phi0;
        StartsSouth = south;
        Equatorial = equatorial;
    }

    public PhotonConstants Constants { get; }

    public double Chi0 { get; }

    public double PChi0 { get; }

    public double Phi0 { get; }

    public bool StartsSouth { get; }

    /// <summary>Gets a value indicating whether the ray lies in the equatorial plane for good (theta0 = 90, beta = 0).</summary>
    public bool Equatorial { get; }

    public static RayGeometry Create(in RayRequest request)
    {
        double inc = request.InclinationDegrees;
        bool south = inc > 90;
        double chiDegrees = south ? 180 - inc : inc;
        (double sin0, double cos0) = DetMath.SinCosPi(chiDegrees / 180);
        double chi0 = chiDegrees == 90 ? Math.PI / 2 : chiDegrees * (Math.PI / 180);
        double alpha = request.Alpha, beta = request.Beta;

        // cos^2 is all the constants need, so the hemisphere does not enter here.
        PhotonConstants constants = PhotonConstants.FromImagePlane(request.Spin, sin0, cos0, alpha, beta);

        if (chiDegrees == 90)
        {
            // In the plane: start in the hemisphere the ray moves into (beta < 0 moves south), toward its pole.
            bool equatorial = beta == 0;
            return new RayGeometry(constants, chi0, -Math.Abs(beta), 0, beta < 0, equatorial);
        }

        if (sin0 == 0)
        {
            // On the axis lambda = 0 and Theta = eta + a^2; a ray toward the pole passes it immediately.
            double speed = Math.Sqrt(constants.Eta + (request.Spin * request.Spin));
            bool throughPole = south ? beta < 0 : beta > 0;
            return new RayGeometry(constants, 0, speed, throughPole ? Math.PI : 0, south, false);
        }

        bool towardPole = south ? beta < 0 : beta > 0;
        double pChi0 = towardPole ? -Math.Abs(beta) : Math.Abs(beta);
        return new RayGeometry(constants, chi0, pChi0, 0, south, false);
    }
}
