using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>One pixel's ray: its start for the tracer, its Bardeen image-plane point, and the photon's conserved energy and angular momentum.</summary>
/// <param name="Start">The tracer's input.</param>
/// <param name="Alpha">Bardeen α (so <c>graviray trace</c> reproduces the ray: see <see cref="Camera.RequestFor"/>).</param>
/// <param name="Beta">Bardeen β.</param>
/// <param name="Energy">Conserved E of the photon, in units where its energy in the camera's frame is 1.</param>
/// <param name="AngularMomentum">Conserved L, same units.</param>
public readonly record struct PixelRay(RayStart Start, double Alpha, double Beta, double Energy, double AngularMomentum);

/// <summary>
/// A pinhole camera in the frame of the zero-angular-momentum observer (ZAMO; Bardeen, Press and Teukolsky 1972,
/// eq. 3.2), which exists everywhere outside the horizon (a static observer does not inside the ergosphere).
/// </summary>
/// <remarks>
/// <para>Frame: forward = -e_r (toward the hole), up = -e_theta (north), right = +e_phi, rolled by CameraTilt.
/// A pixel at normalised screen position (X, Y) (X in [-1, 1] across the width, Y up, square pixels, X shifted
/// by 2 CameraYaw) looks along d = forward + tan(h)(X right + Y up), h the horizontal half field of view.</para>
/// <para>The photon seen there arrives along n = -d. With Sigma = r^2 + a^2 cos^2, Delta = r^2 - 2r + a^2,
/// A = (r^2 + a^2)^2 - a^2 Delta sin^2 and the ZAMO's omega = 2ar/A, its conserved quantities (local energy 1) are
/// L = sqrt(A/Sigma) sin(theta) n_phi and E = sqrt(Sigma Delta / A) + omega L, and Theta(theta0) = Sigma n_theta^2 / E^2.
/// So lambda = L/E gives alpha = -lambda / sin(theta0) and beta = sqrt(Sigma) d_up / E: the trace contract's ray
/// with the same constants and start direction.</para>
/// <para>Per frame, the metric, the ZAMO frame and the observer's angles are computed once; per pixel, only the
/// direction, (alpha, beta) and the start. The constants are taken from (alpha, beta) by the same arithmetic that
/// <c>graviray trace</c> uses, so the command printed for a bad pixel reproduces its ray bit for bit.</para>
/// <para>The trace contract integrates d phi / d lambda_M = Phi(r, theta) with the photon's own constants (as the
/// shared reference does) while r and theta run backward; the photon's true past path has the same r and theta and
/// azimuth -phi. Sky and disc are therefore looked up at ViewAngle - phi.</para>
/// </remarks>
public sealed class Camera
{
    /// <summary>The closest a camera gets to the axis, degrees: the ZAMO's e_phi is undefined on it.</summary>
    public const double MinimumPolarAngle = 1e-5;

    private readonly SceneDescription _scene;
    private readonly int _width;
    private readonly int _height;
    private readonly double _inclination;
    private readonly double _sin;
    private readonly ZamoFrame _zamo;
    private readonly double _sqrtSigma;
    private readonly ObserverPosition _observer;
    private readonly double _tanHalf;
    private readonly double _tiltSin;
    private readonly double _tiltCos;

    /// <summary>Creates the camera of a scene for an image size.</summary>
    /// <param name="scene">The scene (validated).</param>
    /// <param name="width">Image width in pixels.</param>
    /// <param name="height">Image height in pixels.</param>
    public Camera(SceneDescription scene, int width, int height)
    {
        ArgumentNullException.ThrowIfNull(scene);
        _scene = scene;
        _width = width;
        _height = height;
        _inclination = Math.Clamp(scene.ViewInclination, MinimumPolarAngle, 180 - MinimumPolarAngle);
        (double s, double c) = DetMath.SinCosPi(_inclination / 180);
        Metric = new KerrMetric(scene.Spin);
        HasDisc = (scene.Effects & Effects.Disc) != 0;
        DiscInner = scene.DiscInner ?? Metric.Isco(prograde: !scene.CounterRotatingDisc);
        _sin = s;
        _zamo = Metric.Zamo(scene.ViewDistance, s, c);
        _sqrtSigma = Math.Sqrt(_zamo.Sigma);
        _observer = new ObserverPosition(scene.Spin, scene.ViewDistance, _inclination);
        _tanHalf = scene.TanHalfFieldOfView;
        (_tiltSin, _tiltCos) = DetMath.SinCosPi(scene.CameraTilt / 180);
        Settings = PictureTolerance.Settings(scene, width, height);
    }

    /// <summary>Gets the tolerance this frame is traced with: the scene's, else the picture's own (wide rays: see <see cref="Settings"/>).</summary>
    public double Tolerance => Settings.Tolerance;

    /// <summary>Gets the settings this frame's rays are traced with (<see cref="PictureTolerance.Settings"/>).</summary>
    public TraceSettings Settings { get; }

    /// <summary>Gets the metric of the scene's hole (made once per frame).</summary>
    public KerrMetric Metric { get; }

    /// <summary>Gets a value indicating whether the scene shows the disc.</summary>
    public bool HasDisc { get; }

    /// <summary>Gets the disc's inner radius (the scene's, else the ISCO of the disc's sense of rotation).</summary>
    public double DiscInner { get; }

    /// <summary>Gets the camera's azimuth in radians (ViewAngle).</summary>
    public double Azimuth => _scene.ViewAngle * (Math.PI / 180);

    /// <summary>The ray through a point of the image, in pixel units from the top-left corner.</summary>
    /// <param name="x">Horizontal position, 0 to width (pixel centres at i + 0.5).</param>
    /// <param name="y">Vertical position, 0 to height, downward.</param>
    /// <returns>The ray.</returns>
    public PixelRay RayThrough(double x, double y)
    {
        double sx = ((2 * x / _width) - 1) + (2 * _scene.CameraYaw);
        double sy = (1 - (2 * y / _height)) * _height / _width;
        double rx = (_tiltCos * sx) - (_tiltSin * sy);
        double ry = (_tiltSin * sx) + (_tiltCos * sy);
        double right = rx * _tanHalf, up = ry * _tanHalf;
        // The field of view is below 180 degrees, so d always points toward the hole: every ray starts inward,
        // as the trace contract assumes.
        double norm = Math.Sqrt(1 + (right * right) + (up * up));
        right /= norm;
        up /= norm;

        // Arriving direction n = -d: n_phi = -right.
        double angularMomentum = _zamo.AzimuthalRadius * -right;
        double energy = _zamo.Lapse + (_zamo.Omega * angularMomentum);
        double lambda = angularMomentum / energy;
        double alpha = -lambda / _sin;
        double beta = _sqrtSigma * up / energy;
        return new PixelRay(_observer.Launch(alpha, beta), alpha, beta, energy, angularMomentum);
    }

    /// <summary>The horizon and disc that end this scene's rays, made once per frame.</summary>
    /// <param name="settings">The integrator settings.</param>
    /// <returns>The bounds.</returns>
    public TraceBounds Bounds(in TraceSettings settings) => new(Metric, settings, HasDisc, DiscInner, _scene.DiscOuter, (_scene.Effects & Effects.Translucent) != 0, endWhenCaptured: true);

    /// <summary>
    /// The <c>trace</c> contract's request for a pixel's ray, which traces it bit for bit as the renderer did, up to
    /// where the renderer ends a ray proven to fall in (<see cref="TraceBounds.CaptureRadius"/>; the contract traces
    /// it on to the horizon): so every ray the renderer found bad is reproduced exactly.
    /// </summary>
    /// <param name="ray">The pixel's ray.</param>
    /// <returns>The request.</returns>
    public RayRequest RequestFor(in PixelRay ray) =>
        new(_scene.Spin, _scene.ViewDistance, _inclination, ray.Alpha, ray.Beta, HasDisc ? DiscInner : null, HasDisc ? _scene.DiscOuter : null, Settings.ToleranceFor(ray.Start));
}
