using System;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>
/// The integrator tolerance a frame needs, from its pixels: the error in where a ray lands (its direction on the
/// sky, its point on the disc) is at most <see cref="PixelFraction"/> of the frame's smallest pixel.
/// </summary>
/// <remarks>
/// <para>
/// The rule rests on a measurement, not on theory: <c>graviray bench accuracy</c> judges rays of every hard class
/// (generic, polar, far, and near-critical ones 1e-3, 1e-5 and 1e-7 outside Bardeen's critical curve, which wind
/// round the photon shell) against their own solutions at 1e-14. From tolerance 1e-10 to 1e-4 the largest direction
/// error of any class was at most 37 times the tolerance (near-critical 1e-7 at 1e-5, 38 there before p_χ's error
/// threshold, <see cref="Spacetime.KerrPhotonSystem.Threshold"/>; README, "What
/// accuracy costs"), so <see cref="Amplification"/> is 40; no ray's outcome or number of disc crossings changed. So
/// a tolerance of <c>PixelFraction * pixel / Amplification</c> keeps every landing point within a tenth of a pixel,
/// measured as an angle at the camera.
/// </para>
/// <para>
/// Wide rays, whose impact parameter b = sqrt(lambda² + eta) is large (the edges of a wide field seen from afar:
/// up to 270 M in the 2015 path's first frames), err more, in proportion to b: their periapsis lies near u = 1/b,
/// and u is held to an absolute tolerance. The bench's wide class (pixels of the path's first frame with b of at least
/// 50) measured at most 0.27 b times the tolerance from 1e-10 to 1e-5 (0.25 before aimed equator crossings, 0.26 before the predictive step control, 0.28
/// before p_χ's threshold), so <see cref="ImpactAmplification"/> is 0.3:
/// past b = <see cref="ImpactScale"/> (133) a ray is traced at the tolerance times ImpactScale / b
/// (<see cref="Settings"/>, <see cref="TraceSettings.ToleranceFor"/>). With one tolerance for all, such a ray of the
/// film's first frame landed 0.14 pixel off.
/// </para>
/// <para>
/// Near the shadow's edge, where errors grow: a ray's landing error there is still within the measured bound (the
/// near-critical classes are exactly those rays, down to 1e-7 of the critical impact parameter, far inside one
/// pixel of the edge). What grows there is the landing point's sensitivity to where the ray starts, not to the
/// integrator: neighbouring pixels' rays land radians apart on the sky, so an error of a tenth of a pixel's angle
/// is a far smaller fraction of the pixel-to-pixel spread than in the open sky. Rays closer to the curve than
/// 1e-7 (unmeasured) land in the thin photon ring, where the image is already a blend of many windings.
/// </para>
/// <para>
/// The tolerance is clamped to [1e-10, 1e-5], the range where the ratio was measured: at 1e-3 a near-critical ray's
/// outcome changed, and at 1e-11 and 1e-12 the ratio grows past 40 as the reference reaches its own limit. A frame
/// whose pixels are finer than about 4e-8 rad (a field under a degree at 16,000 pixels across) gets 1e-10, and its
/// errors may pass a tenth of a pixel: give it <c>--tolerance</c>.
/// </para>
/// </remarks>
public static class PictureTolerance
{
    /// <summary>The largest landing error allowed, in pixels.</summary>
    public const double PixelFraction = 0.1;

    /// <summary>
    /// The largest measured direction error per unit tolerance, over every ray class of the accuracy bench but the wide
    /// one, whose errors grow with the impact parameter (<see cref="ImpactAmplification"/>).
    /// </summary>
    public const double Amplification = 40;

    /// <summary>
    /// The largest measured direction error per unit tolerance and per M of impact parameter b = sqrt(lambda² + eta),
    /// over wide rays (b from 50 to 270, the pixels of the 2015 path's first frame, r0 = 600, tolerance 1e-10 to 1e-5:
    /// at most 0.27): a wide ray's error grows with b (its periapsis u ≈ 1/b is held to an absolute tolerance), past
    /// <see cref="Amplification"/> beyond b = <see cref="ImpactScale"/>. Those rays get the tolerance over b / ImpactScale.
    /// </summary>
    public const double ImpactAmplification = 0.3;

    /// <summary>The impact parameter, M, above which a ray's tolerance shrinks with it: <see cref="Amplification"/> / <see cref="ImpactAmplification"/>.</summary>
    public const double ImpactScale = Amplification / ImpactAmplification;

    /// <summary>The loosest tolerance the rule gives.</summary>
    public const double Loosest = 1e-5;

    /// <summary>The tightest tolerance the rule gives.</summary>
    public const double Tightest = 1e-10;

    /// <summary>The angle of the frame's smallest pixel, radians: at the corners, where the image plane is steepest.</summary>
    /// <param name="scene">The scene (its field of view).</param>
    /// <param name="width">The frame's width in pixels.</param>
    /// <param name="height">The frame's height in pixels.</param>
    /// <returns>The angle.</returns>
    public static double SmallestPixel(SceneDescription scene, int width, int height)
    {
        ArgumentNullException.ThrowIfNull(scene);
        double tanHalf = scene.TanHalfFieldOfView;
        double step = 2 * tanHalf / width;

        // A pixel at image-plane distance d from the centre subtends step / (1 + d^2) radians across it; the corner
        // is farthest out (yaw shifts the picture sideways by up to 10 widths).
        double x = tanHalf * (1 + (2 * Math.Abs(scene.CameraYaw))), y = tanHalf * height / width;
        return step / (1 + (x * x) + (y * y));
    }

    /// <summary>The tolerance for a frame.</summary>
    /// <param name="scene">The scene.</param>
    /// <param name="width">The frame's width in pixels.</param>
    /// <param name="height">The frame's height in pixels.</param>
    /// <returns>The tolerance, in [<see cref="Tightest"/>, <see cref="Loosest"/>].</returns>
    public static double For(SceneDescription scene, int width, int height)
    {
        double tolerance = PixelFraction * SmallestPixel(scene, width, height) / Amplification;
        return double.IsFinite(tolerance) ? Math.Clamp(tolerance, Tightest, Loosest) : TraceSettings.DefaultTolerance;
    }

    /// <summary>
    /// The settings a frame's rays are traced with: the scene's tolerance for every ray; else the picture's, for wide
    /// rays divided by b / <see cref="ImpactScale"/> (at least <see cref="Tightest"/>).
    /// </summary>
    /// <param name="scene">The scene.</param>
    /// <param name="width">The frame's width in pixels.</param>
    /// <param name="height">The frame's height in pixels.</param>
    /// <returns>The settings (default budget and horizon margin).</returns>
    public static TraceSettings Settings(SceneDescription scene, int width, int height)
    {
        ArgumentNullException.ThrowIfNull(scene);
        double tolerance = Of(scene, width, height);
        return scene.Tolerance is null
            ? TraceSettings.Default with { Tolerance = tolerance, ImpactScale = ImpactScale, ImpactFloor = Math.Min(Tightest, tolerance) }
            : TraceSettings.Default with { Tolerance = tolerance };
    }

    /// <summary>The tolerance a frame is traced with: the scene's own, else the picture's.</summary>
    /// <param name="scene">The scene.</param>
    /// <param name="width">The frame's width in pixels.</param>
    /// <param name="height">The frame's height in pixels.</param>
    /// <returns>The tolerance.</returns>
    public static double Of(SceneDescription scene, int width, int height)
    {
        ArgumentNullException.ThrowIfNull(scene);
        return scene.Tolerance ?? For(scene, width, height);
    }
}
