using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Linq;
using System.Threading.Tasks;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Cli.Reports;

/// <summary>One ray class at one tolerance.</summary>
/// <param name="RayClass">The class.</param>
/// <param name="Rays">How many rays.</param>
/// <param name="Tolerance">The setting judged.</param>
/// <param name="SecondsPerRay">Median over runs of the class's time, per ray.</param>
/// <param name="StepsPerRay">Mean accepted steps.</param>
/// <param name="RhsPerRay">Mean right-hand-side evaluations.</param>
/// <param name="DirectionMedian">Median escape-direction error, rad.</param>
/// <param name="DirectionMax">Largest escape-direction error, rad.</param>
/// <param name="RadiusMedian">Median relative disc-radius error.</param>
/// <param name="RadiusMax">Largest relative disc-radius error.</param>
/// <param name="OutcomesChanged">Rays whose outcome or crossing count differs from the reference.</param>
/// <param name="DirectionMaxPerImpact">Largest escape-direction error over the ray's impact parameter b = sqrt(lambda² + eta), rad per M.</param>
public sealed record RayRow(string RayClass, int Rays, double Tolerance, double SecondsPerRay, double StepsPerRay, double RhsPerRay,
    double DirectionMedian, double DirectionMax, double RadiusMedian, double RadiusMax, int OutcomesChanged, double DirectionMaxPerImpact = double.NaN);

/// <summary>One quality mode at one tolerance, on the default scene's frame.</summary>
/// <param name="Quality">The mode.</param>
/// <param name="Tolerance">The setting judged.</param>
/// <param name="Seconds">Median frame time.</param>
/// <param name="RaysPerPixel">Rays per pixel.</param>
/// <param name="OutcomeChangedFraction">Fraction of pixels whose outcome (horizon / disc / sky) differs from the reference.</param>
/// <param name="MeanColourDifference">Mean over pixels of the largest channel difference (sRGB, 0..1) from the reference.</param>
/// <param name="MaxColourDifference">Largest such difference.</param>
public sealed record ImageRow(QualityMode Quality, double Tolerance, double Seconds, double RaysPerPixel, double OutcomeChangedFraction, double MeanColourDifference, double MaxColourDifference);

/// <summary>One effect switched on alone.</summary>
/// <param name="Effects">The effect.</param>
/// <param name="Seconds">Median frame time.</param>
/// <param name="Rays">Rays traced.</param>
public sealed record EffectRow(Effects Effects, double Seconds, long Rays);

/// <summary>A frame of the 2015 path at the picture's tolerance, against the same frame at 1e-12.</summary>
/// <param name="Frame">The frame of the path (25 fps).</param>
/// <param name="Distance">The camera's r.</param>
/// <param name="Tolerance">The tolerance the picture chose.</param>
/// <param name="Seconds">Its render time.</param>
/// <param name="DefaultSeconds">The render time at the old fixed 1e-9.</param>
/// <param name="PixelsDiffering">Pixels whose 8-bit sRGB colour differs from the reference's at all.</param>
/// <param name="MaxDifference">The largest per-channel difference, in 8-bit levels.</param>
/// <param name="Pixels">Pixels in the frame.</param>
/// <param name="DefaultPixelsDiffering">The same count for the frame at 1e-9.</param>
/// <param name="DefaultMaxDifference">The largest difference at 1e-9.</param>
public sealed record PathFrameRow(int Frame, double Distance, double Tolerance, double Seconds, double DefaultSeconds, int PixelsDiffering, int MaxDifference, int Pixels, int DefaultPixelsDiffering, int DefaultMaxDifference);

/// <summary>What <c>graviray bench accuracy</c> measured.</summary>
/// <param name="RayTolerances">The tolerances judged on rays.</param>
/// <param name="RayReferenceTolerance">The rays' reference tolerance (tighter than every judged one).</param>
/// <param name="Rays">Ray rows.</param>
/// <param name="ImageSize">(width, height) of the frames.</param>
/// <param name="ImageReference">The frames' reference: quality and tolerance.</param>
/// <param name="Images">Image rows.</param>
/// <param name="Effects">Effect rows.</param>
/// <param name="Runs">Timing runs per setting (median taken).</param>
/// <param name="PathFrames">Frames of the 2015 path at the picture's tolerance.</param>
/// <param name="PathSize">(width, height) of those frames.</param>
public sealed record AccuracyReport(
    IReadOnlyList<double> RayTolerances,
    double RayReferenceTolerance,
    IReadOnlyList<RayRow> Rays,
    (int Width, int Height) ImageSize,
    (QualityMode Quality, double Tolerance) ImageReference,
    IReadOnlyList<ImageRow> Images,
    IReadOnlyList<EffectRow> Effects,
    int Runs,
    IReadOnlyList<PathFrameRow> PathFrames,
    (int Width, int Height) PathSize);

/// <summary>Options of the accuracy bench.</summary>
/// <param name="Quick">Fewer settings and smaller frames: under a minute on 2 cores.</param>
/// <param name="Runs">Timing runs per setting.</param>
public sealed record AccuracyBenchOptions(bool Quick = false, int Runs = 3);

/// <summary>
/// Measures what accuracy costs: the integrator tolerance swept over fixed ray classes (generic, near-critical,
/// polar), and tolerance and quality mode over a frame of the default scene, each judged against a reference
/// computed in the same run at a far tighter setting; and each effect's cost alone.
/// </summary>
/// <remarks>
/// Ray classes (fixed, so runs compare): <b>generic</b>, a 24 x 24 grid of the throughput scene (spin 0.9, r0 = 1000,
/// inclination 80, disc 0..20, +-12 M); <b>near-critical</b>, 120 points 1e-5 outside Bardeen's critical curve of
/// that scene, no disc (and, but for --quick, 1e-3 and 1e-7 outside it); <b>polar</b>, observers at inclination 0,
/// 1e-4 and 180 and alpha = 0 rays over the pole; <b>far</b> (not --quick), the grid from r0 = 1e4 and 1e6.
/// This is the one accuracy report of the project (the BenchmarkDotNet suite measures time only).
/// Reference: tolerance 1e-14. Frames: the default scene, reference UltraHigh at tolerance 1e-12.
/// </remarks>
public static class AccuracyBench
{
    /// <summary>The rays' reference tolerance.</summary>
    public const double RayReference = 1e-14;

    /// <summary>The frames' reference tolerance.</summary>
    public const double ImageReferenceTolerance = 1e-12;

    /// <summary>Runs the bench.</summary>
    /// <param name="options">Options.</param>
    /// <param name="sky">Sky texture.</param>
    /// <param name="disc">Disc texture.</param>
    /// <param name="progress">Receives a line per measurement.</param>
    /// <param name="fraction">Called with the fraction of steps done (for a progress bar), or null.</param>
    /// <returns>The report.</returns>
    public static AccuracyReport Run(AccuracyBenchOptions options, Texture sky, Texture disc, Action<string> progress, Action<double>? fraction = null)
    {
        ArgumentNullException.ThrowIfNull(options);
        ArgumentNullException.ThrowIfNull(progress);
        double[] rayTolerances = options.Quick ? [1e-3, 1e-5, 1e-7, 1e-9, 1e-11] : [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
        var classes = options.Quick
            ? new (string Name, RayRequest[] Rays)[] { ("generic", Generic()), ("near-critical", NearCritical()), ("polar", Polar()) }
            : [("generic", Generic()), ("near-critical 1e-3", NearCritical(1e-3)), ("near-critical", NearCritical()), ("near-critical 1e-7", NearCritical(1e-7)), ("polar", Polar()), ("far", Far()), ("wide", Wide())];
        (int w, int h) = options.Quick ? (96, 72) : (240, 180);
        double[] imageTolerances = options.Quick ? [1e-5, 1e-9] : [1e-4, 1e-6, 1e-8, 1e-10];
        Effects[] effects = [Scenes.Effects.None, Scenes.Effects.Sky, Scenes.Effects.Disc, Scenes.Effects.Disc | Scenes.Effects.Redshift, Scenes.Effects.Disc | Scenes.Effects.Beaming, Scenes.Effects.Disc | Scenes.Effects.Blackbody];

        (int pw, int ph) = options.Quick ? (160, 120) : (400, 300);
        int[] pathFrames = options.Quick ? [0, 5681] : [0, 1894, 3788, 4900, 5681];

        // Progress by steps: each ray class and tolerance, each quality and tolerance, each effect, each path frame.
        int steps = (classes.Length * rayTolerances.Length) + (Enum.GetValues<QualityMode>().Length * imageTolerances.Length) + effects.Length + pathFrames.Length, done = 0;
        void Step(string line)
        {
            progress(line);
            fraction?.Invoke((double)++done / steps);
        }

        var rayRows = new List<RayRow>();
        foreach ((string name, RayRequest[] rays) in classes)
        {
            RayResult[] reference = TraceAll(rays, RayReference);
            foreach (double tolerance in rayTolerances)
            {
                (RayResult[] results, double seconds) = Timed(options.Runs, () => TraceAll(rays, tolerance));
                rayRows.Add(Judge(name, rays, tolerance, seconds, results, reference));
                Step(FormattableString.Invariant($"rays {name} at {tolerance:0e0}: {seconds / rays.Length * 1e6:F1} us per ray"));
            }
        }

        var scene = new SceneDescription();
        Frame referenceFrame = new FrameRenderer(scene with { Tolerance = ImageReferenceTolerance }, new RenderSettings(w, h, QualityMode.UltraHigh), sky, disc).Render();
        Outcome[] referenceOutcomes = Classify(scene with { Tolerance = ImageReferenceTolerance }, w, h);
        var imageRows = new List<ImageRow>();
        foreach (QualityMode quality in Enum.GetValues<QualityMode>())
        {
            foreach (double tolerance in imageTolerances)
            {
                SceneDescription s = scene with { Tolerance = tolerance };
                (Frame frame, double seconds) = Timed(options.Runs, () => new FrameRenderer(s, new RenderSettings(w, h, quality), sky, disc).Render());
                Outcome[] outcomes = Classify(s, w, h, quality);
                imageRows.Add(JudgeImage(quality, tolerance, seconds, frame, referenceFrame, outcomes, referenceOutcomes));
                Step(FormattableString.Invariant($"frame {quality} at {tolerance:0e0}: {seconds:F2} s"));
            }
        }

        var effectRows = new List<EffectRow>();
        foreach (Effects effect in effects)
        {
            (Frame frame, double seconds) = Timed(options.Runs, () => new FrameRenderer(scene with { Effects = effect }, new RenderSettings(w, h, QualityMode.High), sky, disc).Render());
            effectRows.Add(new EffectRow(effect, seconds, frame.Report.Rays));
            Step($"effect {EffectNames.Format(effect)}: {seconds:F2} s");
        }

        // The 2015 path at the film's quality: the picture's tolerance against 1e-12, and its time against 1e-9.
        var pathRows = new List<PathFrameRow>();
        var path = new DefaultPathSceneGenerator();
        foreach (int f in pathFrames)
        {
            SceneDescription frameScene = path.Frame(new SceneDescription(), f, 25);
            var settings = new RenderSettings(pw, ph, QualityMode.High);
            Frame reference = new FrameRenderer(frameScene with { Tolerance = ImageReferenceTolerance }, settings, sky, disc).Render();
            var picture = new FrameRenderer(frameScene, settings, sky, disc);
            (Frame frame, double seconds) = Timed(options.Runs, picture.Render);
            (Frame fixedFrame, double fixedSeconds) = Timed(options.Runs, () => new FrameRenderer(frameScene with { Tolerance = TraceSettings.DefaultTolerance }, settings, sky, disc).Render());
            (int differing, int worst) = Differences(frame, reference);
            (int fixedDiffering, int fixedWorst) = Differences(fixedFrame, reference);
            pathRows.Add(new PathFrameRow(f, frameScene.ViewDistance, picture.Camera.Tolerance, seconds, fixedSeconds, differing, worst, frame.Pixels.Length, fixedDiffering, fixedWorst));
            Step(FormattableString.Invariant($"path frame {f} at {picture.Camera.Tolerance:0.0e0}: {seconds:F2} s against {fixedSeconds:F2} s at 1e-9; pixels differing from 1e-12: {differing} against {fixedDiffering}"));
        }

        return new AccuracyReport(rayTolerances, RayReference, rayRows, (w, h), (QualityMode.UltraHigh, ImageReferenceTolerance), imageRows, effectRows, options.Runs, pathRows, (pw, ph));
    }

    /// <summary>Pixels whose 8-bit sRGB colour differs from the reference's at all, and the largest difference in levels.</summary>
    private static (int Differing, int Worst) Differences(Frame frame, Frame reference)
    {
        int differing = 0, worst = 0;
        for (int i = 0; i < frame.Pixels.Length; i++)
        {
            Rgb a = frame.Pixels[i], b = reference.Pixels[i];
            int d = Math.Max(Math.Abs(Srgb.ToCode(a.R) - Srgb.ToCode(b.R)), Math.Max(Math.Abs(Srgb.ToCode(a.G) - Srgb.ToCode(b.G)), Math.Abs(Srgb.ToCode(a.B) - Srgb.ToCode(b.B))));
            differing += d > 0 ? 1 : 0;
            worst = Math.Max(worst, d);
        }

        return (differing, worst);
    }

    /// <summary>Each pixel's outcome class at its centre ray (the colour-free part of the comparison).</summary>
    private enum Outcome : byte
    {
        Other,
        Horizon,
        Disc,
        Sky,
    }

    /// <summary>
    /// The outcome per pixel as the quality mode would decide it: render with flat colours per outcome (sky white,
    /// disc red, shadow black) and classify each pixel by its dominant colour, so interpolated blocks count as
    /// the mode really shows them.
    /// </summary>
    private static Outcome[] Classify(SceneDescription scene, int w, int h, QualityMode quality = QualityMode.UltraHigh)
    {
        Texture white = Texture.FromLinear(1, 1, [new Rgb(1, 1, 1)]);
        Texture red = Texture.FromLinear(1, 1, [new Rgb(1, 0, 0)]);
        Frame frame = new FrameRenderer(scene with { Effects = Scenes.Effects.Sky | Scenes.Effects.Disc }, new RenderSettings(w, h, quality), white, red).Render();
        return frame.Pixels.Select(p => p.R < 0.5 ? Outcome.Horizon : p.G < 0.5 ? Outcome.Disc : Outcome.Sky).ToArray();
    }

    private static ImageRow JudgeImage(QualityMode quality, double tolerance, double seconds, Frame frame, Frame reference, Outcome[] outcomes, Outcome[] referenceOutcomes)
    {
        double sum = 0, max = 0;
        int changed = 0;
        for (int i = 0; i < frame.Pixels.Length; i++)
        {
            Rgb a = frame.Pixels[i], b = reference.Pixels[i];
            double d = Math.Max(Math.Abs(Srgb.ToCode(a.R) - Srgb.ToCode(b.R)), Math.Max(Math.Abs(Srgb.ToCode(a.G) - Srgb.ToCode(b.G)), Math.Abs(Srgb.ToCode(a.B) - Srgb.ToCode(b.B)))) / 255.0;
            sum += d;
            max = Math.Max(max, d);
            changed += outcomes[i] != referenceOutcomes[i] ? 1 : 0;
        }

        return new ImageRow(quality, tolerance, seconds, frame.Report.RaysPerPixel, (double)changed / frame.Pixels.Length, sum / frame.Pixels.Length, max);
    }

    private static RayRow Judge(string name, RayRequest[] rays, double tolerance, double seconds, RayResult[] results, RayResult[] reference)
    {
        int count = rays.Length;
        double perImpact = 0;
        var direction = new List<double>();
        var radius = new List<double>();
        int changed = 0;
        double steps = 0, rhs = 0;
        for (int i = 0; i < results.Length; i++)
        {
            steps += results[i].Steps;
            rhs += results[i].RhsEvaluations;
            if (results[i].Outcome != reference[i].Outcome || results[i].Crossings != reference[i].Crossings)
            {
                changed++;
            }
            else if (reference[i].Outcome == RayOutcome.Escaped)
            {
                double angle = Angle(results[i], reference[i]);
                direction.Add(angle);
                PhotonConstants c = rays[i].Start().Constants;
                perImpact = Math.Max(perImpact, angle / Math.Sqrt(c.Lambda2 + c.Eta));
            }
            else if (reference[i].Outcome == RayOutcome.Disc)
            {
                radius.Add(Math.Abs(results[i].R - reference[i].R) / reference[i].R);
            }
        }

        return new RayRow(name, count, tolerance, seconds / count, steps / count, rhs / count,
            Median(direction), direction.Count > 0 ? direction.Max() : double.NaN, Median(radius), radius.Count > 0 ? radius.Max() : double.NaN, changed,
            direction.Count > 0 ? perImpact : double.NaN);
    }

    private static double Median(List<double> values)
    {
        if (values.Count == 0)
        {
            return double.NaN;
        }

        values.Sort();
        return values[values.Count / 2];
    }

    /// <summary>The angle between two rays' asymptotic directions, radians (stable for tiny angles).</summary>
    /// <param name="a">One ray.</param>
    /// <param name="b">The other.</param>
    /// <returns>The angle.</returns>
    public static double Angle(in RayResult a, in RayResult b)
    {
        double ax = Math.Sin(a.Theta) * Math.Cos(a.Phi), ay = Math.Sin(a.Theta) * Math.Sin(a.Phi), az = Math.Cos(a.Theta);
        double bx = Math.Sin(b.Theta) * Math.Cos(b.Phi), by = Math.Sin(b.Theta) * Math.Sin(b.Phi), bz = Math.Cos(b.Theta);
        double d = Math.Sqrt(((ax - bx) * (ax - bx)) + ((ay - by) * (ay - by)) + ((az - bz) * (az - bz)));
        return 2 * Math.Asin(Math.Min(1, d / 2));
    }

    private static (T Result, double Seconds) Timed<T>(int runs, Func<T> work)
    {
        T result = work(); // warm-up, and the result judged
        var times = new List<double>();
        for (int i = 0; i < runs; i++)
        {
            var watch = Stopwatch.StartNew();
            result = work();
            times.Add(watch.Elapsed.TotalSeconds);
        }

        times.Sort();
        return (result, times[times.Count / 2]);
    }

    /// <summary>Traces rays in parallel at a tolerance.</summary>
    /// <param name="rays">The rays.</param>
    /// <param name="tolerance">The tolerance.</param>
    /// <param name="threads">Threads, 0 for all cores.</param>
    /// <returns>The results, in order.</returns>
    public static RayResult[] TraceAll(RayRequest[] rays, double tolerance, int threads = 0)
    {
        ArgumentNullException.ThrowIfNull(rays);
        TraceSettings settings = TraceSettings.Default with { Tolerance = tolerance };
        var results = new RayResult[rays.Length];
        var options = new ParallelOptions { MaxDegreeOfParallelism = threads > 0 ? threads : Environment.ProcessorCount };
        Parallel.For(0, rays.Length, options, i => results[i] = RayTracer.Trace(rays[i], settings));
        return results;
    }

    /// <summary>
    /// The generic class: an n x n grid of pixel centres of the throughput scene (spin 0.9, r0 = 1000, inclination 80,
    /// disc 0..20, +-12 M), row by row in beta; the class uses n = 24.
    /// </summary>
    /// <param name="n">Rays across.</param>
    /// <returns>The rays.</returns>
    public static RayRequest[] Generic(int n = 24)
    {
        var rays = new RayRequest[n * n];
        for (int j = 0; j < n; j++)
        {
            for (int i = 0; i < n; i++)
            {
                rays[(j * n) + i] = new RayRequest(0.9, 1000, 80, -12 + (24 * (i + 0.5) / n), -12 + (24 * (j + 0.5) / n), 0, 20);
            }
        }

        return rays;
    }

    /// <summary>Points (1 + epsilon) outside Bardeen's curve (a = 0.9, inclination 80) around the shadow, no disc.</summary>
    /// <param name="epsilon">Relative distance outside the curve (the class uses 1e-5).</param>
    /// <param name="count">How many points (at most the 162 samples of the visible photon shell).</param>
    /// <returns>The rays.</returns>
    public static RayRequest[] NearCritical(double epsilon = 1e-5, int count = 120)
    {
        double a = 0.9, theta0 = 80 * Math.PI / 180, s = Math.Sin(theta0), c = Math.Cos(theta0);
        double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
        var points = new List<(double Alpha, double Beta)>();
        for (int i = 0; i <= 80; i++)
        {
            (double lambda, double eta) = Kerr.CriticalConstants(a, rMin + ((rMax - rMin) * i / 80));
            double beta2 = eta + (a * a * c * c) - (lambda * lambda * c * c / (s * s));
            if (beta2 > 0)
            {
                points.Add((-lambda / s, Math.Sqrt(beta2)));
                points.Add((-lambda / s, -Math.Sqrt(beta2)));
            }
        }

        double centre = points.Average(p => p.Alpha);
        return points.Take(count).Select(p => new RayRequest(a, 1000, 80, centre + ((1 + epsilon) * (p.Alpha - centre)), (1 + epsilon) * p.Beta)).ToArray();
    }

    /// <summary>
    /// The wide class: pixel centres of the 2015 path's first frame at the film's 1600 x 1200 (r0 = 600, a 40 x 30
    /// grid), those with impact parameter b = sqrt(lambda² + eta) of at least 50 (up to about 270), the rays whose
    /// error grows with b (<c>PictureTolerance.ImpactAmplification</c>).
    /// </summary>
    /// <returns>The rays.</returns>
    public static RayRequest[] Wide()
    {
        var camera = new Camera(new DefaultPathSceneGenerator().Frame(new SceneDescription(), 0, 25), 1600, 1200);
        var rays = new List<RayRequest>();
        for (int j = 0; j < 30; j++)
        {
            for (int i = 0; i < 40; i++)
            {
                PixelRay ray = camera.RayThrough((40 * i) + 20, (40 * j) + 20);
                PhotonConstants c = ray.Start.Constants;
                if (c.Lambda2 + c.Eta >= 50 * 50)
                {
                    rays.Add(camera.RequestFor(ray) with { Tolerance = null });
                }
            }
        }

        return rays.ToArray();
    }

    /// <summary>The far class: the generic grid (10 x 10) seen from r0 = 1e4 and 1e6.</summary>
    /// <returns>The rays.</returns>
    public static RayRequest[] Far() =>
        Generic(10).Select(r => r with { Distance = 1e4 }).Concat(Generic(10).Select(r => r with { Distance = 1e6 })).ToArray();

    /// <summary>The polar class: on-axis and near-axis observers, and rays over the pole.</summary>
    /// <returns>The rays.</returns>
    public static RayRequest[] Polar()
    {
        var rays = new List<RayRequest>();
        foreach (double inclination in new[] { 0.0, 1e-4, 180.0 })
        {
            for (int i = 0; i < 24; i++)
            {
                double angle = 2 * Math.PI * i / 24;
                rays.Add(new RayRequest(0.9, 1000, inclination, 9 * Math.Cos(angle), 9 * Math.Sin(angle), 0, 20));
            }
        }

        for (int i = 0; i < 24; i++)
        {
            rays.Add(new RayRequest(0.9, 1000, 80, 0, -20 + (1.7 * i), 0, 20));
        }

        return rays.ToArray();
    }
}
