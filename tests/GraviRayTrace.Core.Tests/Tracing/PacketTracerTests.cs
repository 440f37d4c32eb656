using System;
using System.Collections.Generic;
using GraviRayTrace.Numerics;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class PacketTracerTests
{
    public static TheoryData<string> Classes => new() { "near-critical", "polar", "near-extremal", "equatorial", "far", "camera", "wide" };

    public static TheoryData<PacketWidth> Widths => new() { PacketWidth.Two512, PacketWidth.Four256, PacketWidth.Eight128 };

    public static TheoryData<PacketWidth, string> WidthsAndClasses()
    {
        var data = new TheoryData<PacketWidth, string>();
        foreach (PacketWidth width in Widths)
        {
            foreach (string name in Classes)
            {
                data.Add(width, name);
            }
        }

        return data;
    }

    [Fact]
    public void VectorSinCosIsTheScalarOneBitForBitInEveryWidth()
    {
        SinCosBits<Lanes512>();
        SinCosBits<Lanes256>();
        SinCosBits<Lanes128>();
    }

    [Fact]
    public void VectorInverseFifthRootIsTheScalarOneBitForBitInEveryWidth()
    {
        InverseFifthRootBits<Lanes512>();
        InverseFifthRootBits<Lanes256>();
        InverseFifthRootBits<Lanes128>();
    }

    [Fact]
    public void LaneBitsMinAndSqrtAreTheScalarOnesInEveryWidth()
    {
        LaneOperations<Lanes512>();
        LaneOperations<Lanes256>();
        LaneOperations<Lanes128>();
    }

    private static void LaneOperations<TLanes>()
        where TLanes : struct, ILanes<TLanes>
    {
        // Bits: lane l in bit l, for every lane alone and for a mixed mask.
        double[] lanes = new double[LaneBits.Count], other = new double[LaneBits.Count], result = new double[LaneBits.Count];
        for (int l = 0; l < LaneBits.Count; l++)
        {
            Array.Clear(lanes);
            lanes[l] = BitConverter.Int64BitsToDouble(-1);
            Assert.Equal(1u << l, TLanes.Bits(TLanes.Load(ref lanes[0])));
        }

        double[] values = { 0.0, -0.0, 1e-300, 0.5, 2, 7.3e9, double.PositiveInfinity, double.NaN, 1e-10, 3, 0.25, 1e300, 4, 9, 1.5, 0.1 };
        for (int l = 0; l < LaneBits.Count; l++)
        {
            lanes[l] = values[l];
            other[l] = values[(l * 7) % values.Length];
        }

        Assert.Equal((1u << 5) | (1u << 8), TLanes.Bits(TLanes.Equal(TLanes.Load(ref lanes[0]), TLanes.Create(1e-10)) | TLanes.Equal(TLanes.Load(ref lanes[0]), TLanes.Create(7.3e9))));
        TLanes.Store(TLanes.Sqrt(TLanes.Load(ref lanes[0])), ref result[0]);
        for (int l = 0; l < LaneBits.Count; l++)
        {
            Assert.True(BitConverter.DoubleToInt64Bits(Math.Sqrt(lanes[l])) == BitConverter.DoubleToInt64Bits(result[l]), $"{typeof(TLanes).Name}: sqrt({lanes[l]:R})");
        }

        TLanes.Store(TLanes.Min(TLanes.Load(ref lanes[0]), TLanes.Load(ref other[0])), ref result[0]);
        for (int l = 0; l < LaneBits.Count; l++)
        {
            double expected = Math.Min(lanes[l], other[l]);
            Assert.True(double.IsNaN(expected) ? double.IsNaN(result[l]) : BitConverter.DoubleToInt64Bits(expected) == BitConverter.DoubleToInt64Bits(result[l]), $"{typeof(TLanes).Name}: min({lanes[l]:R}, {other[l]:R}): {result[l]:R}");
        }
    }

    private static void SinCosBits<TLanes>()
        where TLanes : struct, ILanes<TLanes>
    {
        var random = new Random(1216);
        var xs = new List<double> { 0, -0.0, 1e-300, -1e-12, 7.450580596923828e-9, 7.45e-9, Math.PI / 4, -Math.PI / 4, Math.BitIncrement(Math.PI / 4), Math.PI / 2, Math.PI, 3 * Math.PI / 2, 2 * Math.PI, 823549.6, 823549.7, 1e7, double.NaN, double.PositiveInfinity, double.NegativeInfinity };
        for (int k = -40; k <= 40; k++)
        {
            // Next to multiples of pi/2, where the reduction cancels and refines.
            double m = k * Math.PI / 2;
            xs.Add(m);
            xs.Add(Math.BitIncrement(m));
            xs.Add(Math.BitDecrement(m));
            xs.Add(m + 1e-9);
        }

        for (int i = 0; i < 4000; i++)
        {
            double scale = Math.Pow(10, random.Next(-10, 6));
            xs.Add((random.NextDouble() - 0.5) * 2 * scale);
        }

        double[] lanes = new double[LaneBits.Count], sins = new double[LaneBits.Count], coses = new double[LaneBits.Count];
        for (int start = 0; start < xs.Count; start += LaneBits.Count)
        {
            for (int l = 0; l < LaneBits.Count; l++)
            {
                lanes[l] = xs[Math.Min(start + l, xs.Count - 1)];
            }

            DetMath.SinCos(TLanes.Load(ref lanes[0]), out TLanes sin, out TLanes cos);
            TLanes.Store(sin, ref sins[0]);
            TLanes.Store(cos, ref coses[0]);
            for (int l = 0; l < LaneBits.Count; l++)
            {
                (double s, double c) = DetMath.SinCos(lanes[l]);
                Assert.True(BitConverter.DoubleToInt64Bits(s) == BitConverter.DoubleToInt64Bits(sins[l]), $"{typeof(TLanes).Name}: sin({lanes[l]:R}): {s:R} scalar, {sins[l]:R} vector");
                Assert.True(BitConverter.DoubleToInt64Bits(c) == BitConverter.DoubleToInt64Bits(coses[l]), $"{typeof(TLanes).Name}: cos({lanes[l]:R}): {c:R} scalar, {coses[l]:R} vector");
            }
        }
    }

    private static void InverseFifthRootBits<TLanes>()
        where TLanes : struct, ILanes<TLanes>
    {
        // The step control's root: its band of errors, the range's ends and every binary exponent between.
        var random = new Random(5);
        var xs = new List<double> { 1, 0.5, 2, 32, Math.ScaleB(1, -1000), Math.ScaleB(1, 1000), StepControl.FullGrowthError, StepControl.NoGrowthError, 0.9999999999999999 };
        for (int i = 0; i < 8000; i++)
        {
            xs.Add(i % 2 == 0
                ? StepControl.FullGrowthError + ((StepControl.NoGrowthError - StepControl.FullGrowthError) * random.NextDouble())
                : Math.ScaleB(1 + random.NextDouble(), random.Next(-1000, 1000)));
        }

        double[] lanes = new double[LaneBits.Count], roots = new double[LaneBits.Count];
        for (int start = 0; start < xs.Count; start += LaneBits.Count)
        {
            for (int l = 0; l < LaneBits.Count; l++)
            {
                lanes[l] = xs[Math.Min(start + l, xs.Count - 1)];
            }

            TLanes.Store(DetMath.InverseFifthRootFixed(TLanes.Load(ref lanes[0])), ref roots[0]);
            for (int l = 0; l < LaneBits.Count; l++)
            {
                double expected = DetMath.InverseFifthRootFixed(lanes[l]);
                Assert.True(BitConverter.DoubleToInt64Bits(expected) == BitConverter.DoubleToInt64Bits(roots[l]), $"{typeof(TLanes).Name}: {lanes[l]:R}: {expected:R} scalar, {roots[l]:R} vector");
            }
        }
    }

    [Theory]
    [MemberData(nameof(WidthsAndClasses))]
    public void PacketsTraceEveryRayOfAHardClassToTheScalarBits(PacketWidth width, string name)
    {
        (RayStart[] starts, TraceBounds[] bounds, TraceSettings settings) = Class(name);
        var scalar = new RayResult[starts.Length];
        var packed = new RayResult[starts.Length];
        for (int i = 0; i < starts.Length; i++)
        {
            scalar[i] = RayTracer.Trace(starts[i], bounds[i], settings);
        }

        TracePackets(starts, bounds, settings, packed, width);
        var outcomes = new HashSet<RayOutcome>();
        for (int i = 0; i < starts.Length; i++)
        {
            AssertSameBits(scalar[i], packed[i], $"{name} ray {i}");
            outcomes.Add(scalar[i].Outcome);
        }

        // Lanes refill as rays end: a batch that is not a multiple of the width, in another order, gives the same.
        int n = starts.Length - 3;
        var reversed = new RayStart[n];
        var reversedBounds = new TraceBounds[n];
        for (int i = 0; i < n; i++)
        {
            reversed[i] = starts[n - 1 - i];
            reversedBounds[i] = bounds[n - 1 - i];
        }

        var again = new RayResult[n];
        TracePackets(reversed, reversedBounds, settings, again, width);
        for (int i = 0; i < n; i++)
        {
            AssertSameBits(scalar[n - 1 - i], again[i], $"{name} ray {n - 1 - i} reordered");
        }

        Assert.True(name != "camera" || outcomes.Count >= 3, "the camera class should reach the sky, the disc and the horizon");
    }

    [Theory]
    [MemberData(nameof(Widths))]
    public void AStepBudgetAndAnUndeterminedRayEndTheSameWay(PacketWidth width)
    {
        (RayStart[] starts, TraceBounds[] bounds, _) = Class("near-critical");
        TraceSettings settings = TraceSettings.Default with { MaxSteps = 30 };
        var packed = new RayResult[starts.Length];
        TracePackets(starts, bounds, settings, packed, width);
        int undetermined = 0;
        for (int i = 0; i < starts.Length; i++)
        {
            RayResult scalar = RayTracer.Trace(starts[i], bounds[i], settings);
            AssertSameBits(scalar, packed[i], $"ray {i}");
            undetermined += scalar.Outcome == RayOutcome.Undetermined ? 1 : 0;
        }

        Assert.True(undetermined > 10, $"{undetermined} rays ran out of steps");
    }

    [Theory]
    [MemberData(nameof(Widths))]
    public void StartsNoCameraMakesEndAsOneRayAtATimeInAnyLane(PacketWidth width)
    {
        // The packet prepares its rays' first steps sixteen at a time. Starts no camera makes, mixed among camera rays
        // (a derivative near 1e300 next to the pole, a NaN momentum, an infinite u), must still end with the scalar
        // bits, whatever lane they land in and whatever lane a batch's end leaves unfilled.
        (RayStart[] camera, TraceBounds[] cameraBounds, _) = Class("camera");
        TraceBounds bounds = cameraBounds[0];
        TraceSettings settings = TraceSettings.Default with { MaxSteps = 30 };
        var starts = new List<RayStart>();
        for (int i = 0; i < 37; i++)
        {
            RayStart start = camera[i % camera.Length];
            KerrState y = start.State;
            switch (i % 4)
            {
                case 1:
                    y[KerrPhotonSystem.Chi] = 1e-98;
                    break;
                case 2:
                    y[KerrPhotonSystem.PU] = double.NaN;
                    break;
                case 3:
                    y[KerrPhotonSystem.U] = double.PositiveInfinity;
                    break;
            }

            starts.Add(start with { State = y });
        }

        var packed = new RayResult[starts.Count];
        RayTracer.TracePackets(starts.ToArray(), bounds, settings, packed, width);
        for (int i = 0; i < starts.Count; i++)
        {
            AssertSameBits(RayTracer.Trace(starts[i], bounds, settings), packed[i], $"start {i}");
        }
    }

    [Theory]
    [MemberData(nameof(Widths))]
    public void PacketsAllocateNothing(PacketWidth width)
    {
        (RayStart[] starts, TraceBounds[] bounds, TraceSettings settings) = Class("camera");
        var results = new RayResult[starts.Length];
        RayTracer.TracePackets(starts, bounds[0], settings, results, width); // JIT and first-use allocations
        long before = GC.GetAllocatedBytesForCurrentThread();
        RayTracer.TracePackets(starts, bounds[0], settings, results, width);
        long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
        Assert.Equal(0, allocated);
    }

    [Fact]
    public void TheNearCriticalClassTracesItsRaysWithAndWithoutADisc()
    {
        // Each ray keeps its own bounds (a fixture that kept the last request's gave every ray a disc).
        (_, TraceBounds[] bounds, _) = Class("near-critical");
        Assert.Contains(bounds, b => b.HasDisc);
        Assert.Contains(bounds, b => !b.HasDisc);
    }

    [Fact]
    public void AStartAndBoundsOfDifferentSpinsAreRefused()
    {
        RayRequest ray = new(0.9, 1000, 80, 3, 2);
        TraceBounds other = new RayRequest(0.5, 1000, 80, 3, 2).Bounds(TraceSettings.Default);
        Assert.Throws<ArgumentException>(() => RayTracer.Trace(ray.Start(), other, TraceSettings.Default));
        var results = new RayResult[2];
        Assert.Throws<ArgumentException>(() => RayTracer.TracePackets(new[] { ray.Start(), ray.Start() }, other, TraceSettings.Default, results, PacketWidth.Four256));
    }

    [Fact]
    public void ThePacketsEventMasksFlagWhatOneRayAtATimeFlagsOnRandomStates()
    {
        // One predicate (EventMasks) serves both; this holds it to the scalar EventFlags' candidates lane by lane, on
        // random steps around every threshold, so an event the scalar code flags is never stepped over in a packet.
        var random = new Random(26);
        RayStart start = new RayRequest(0.9, 1000, 80, 3, 2).Start();
        var withDisc = new RayRequest(0.9, 1000, 90, 3, 0, 3, 20).Bounds(TraceSettings.Default);
        double[] u0 = new double[LaneBits.Count], u1 = new double[LaneBits.Count], chi1 = new double[LaneBits.Count], uH = new double[LaneBits.Count];
        double[] notEquatorial = new double[LaneBits.Count], poles = new double[LaneBits.Count], edges = new double[LaneBits.Count];
        double[] thresholds = { 0, 1.0 / 20, 1.0 / 3, 0.5, 0.7, RayTracer.HalfPi };
        for (int round = 0; round < 2000; round++)
        {
            var flags = new EventFlags[LaneBits.Count];
            for (int l = 0; l < LaneBits.Count; l++)
            {
                double Near() => thresholds[random.Next(thresholds.Length)] + (random.Next(3) - 1) * Math.Pow(10, -random.Next(1, 17)) + (random.Next(4) == 0 ? random.NextDouble() - 0.5 : 0);
                u0[l] = Near();
                u1[l] = Near();
                chi1[l] = Near() - (random.Next(3) == 0 ? 1e-3 : 0);
                bool equatorial = random.Next(2) == 0, through = random.Next(2) == 0;
                var ray = new RayProgress(start with { Equatorial = equatorial, Constants = through ? new PhotonConstants(0.9, 0, 20) : start.Constants }, withDisc, Math.PI, 1e-9);
                flags[l] = new EventFlags(u0[l], u1[l], chi1[l], ray, withDisc);
                uH[l] = ray.UHorizon;
                notEquatorial[l] = Lane1.Mask(!ray.Equatorial).Value;
                poles[l] = Lane1.Mask(ray.ThroughPoles).Value;
                edges[l] = Lane1.Mask(ray.Equatorial && withDisc.HasDisc).Value;
            }

            var masks = new EventMasks<Lanes256>(Lanes256.Load(ref u0[0]), Lanes256.Load(ref u1[0]), Lanes256.Load(ref chi1[0]), Lanes256.Load(ref uH[0]), Lanes256.Load(ref notEquatorial[0]), Lanes256.Load(ref poles[0]), Lanes256.Load(ref edges[0]), Lanes256.Create(1 / withDisc.DiscOuter), Lanes256.Create(1 / withDisc.DiscInner));
            uint any = Lanes256.Bits(masks.Any);
            for (int l = 0; l < LaneBits.Count; l++)
            {
                Assert.True(flags[l].Any == ((any >> l & 1) != 0), $"round {round} lane {l}: u0 {u0[l]:R}, u1 {u1[l]:R}, chi1 {chi1[l]:R}: scalar {flags[l].Candidates}, packet {any >> l & 1}");
            }
        }
    }

    /// <summary>The packet path for rays of their own bounds: one packet run per run of rays with the same bounds.</summary>
    private static void TracePackets(RayStart[] starts, TraceBounds[] bounds, in TraceSettings settings, RayResult[] results, PacketWidth width)
    {
        for (int i = 0; i < starts.Length;)
        {
            int end = i + 1;
            while (end < starts.Length && bounds[end].Equals(bounds[i]))
            {
                end++;
            }

            RayTracer.TracePackets(starts.AsSpan(i, end - i), bounds[i], settings, results.AsSpan(i, end - i), width);
            i = end;
        }
    }

    private static (RayStart[] Starts, TraceBounds[] Bounds, TraceSettings Settings) Class(string name)
    {
        var starts = new List<RayStart>();
        var bounds = new List<TraceBounds>();
        TraceSettings settings = TraceSettings.Default;
        void Add(RayRequest request)
        {
            starts.Add(request.Start());
            bounds.Add(request.Bounds(settings));
        }

        switch (name)
        {
            case "near-critical":
            {
                // 1e-7 and 1e-4 outside Bardeen's critical curve of a = 0.9 seen from inclination 80: rays that wind
                // round the photon shell, with and without a disc.
                double a = 0.9, sin = Math.Sin(80 * Math.PI / 180), cos = Math.Cos(80 * Math.PI / 180);
                double rMin = Kerr.EquatorialPhotonOrbit(a, true), rMax = Kerr.EquatorialPhotonOrbit(a, false);
                for (int i = 0; i <= 30; i++)
                {
                    (double lambda, double eta) = Kerr.CriticalConstants(a, rMin + ((rMax - rMin) * i / 30));
                    double beta2 = eta + (a * a * cos * cos) - (lambda * lambda * cos * cos / (sin * sin));
                    if (beta2 <= 0)
                    {
                        continue;
                    }

                    foreach (double epsilon in new[] { 1e-7, 1e-4 })
                    {
                        Add(new RayRequest(a, 1000, 80, (1 + epsilon) * -lambda / sin, (1 + epsilon) * Math.Sqrt(beta2)));
                        Add(new RayRequest(a, 1000, 80, (1 + epsilon) * -lambda / sin, -(1 + epsilon) * Math.Sqrt(beta2), 0, 20));
                    }
                }

                break;
            }

            case "polar":
                foreach (double inclination in new[] { 0.0, 1e-4, 180.0 })
                {
                    for (int i = 0; i < 16; i++)
                    {
                        Add(new RayRequest(0.9, 1000, inclination, 0, -12 + (24 * i / 15.0), 0, 20, null));

                        if (inclination == 0)
                        {
                            // And a lambda that is a rounding error of 0, traced through the pole too (either side).
                            Add(new RayRequest(0.9, 1000, 80, i % 2 == 0 ? 1e-15 : -1e-15, -12 + (24 * i / 15.0), 0, 20, null));
                        }
                    }
                }

                break;
            case "near-extremal":
                for (int i = 0; i < 40; i++)
                {
                    Add(new RayRequest(0.9999, 500, 60, -8 + (16 * (i % 8) / 7.0), -8 + (16 * (i / 8) / 4.0), null, 20, null));
                }

                break;
            case "equatorial":
                for (int i = 0; i < 32; i++)
                {
                    Add(new RayRequest(0.9, 50, 90, -12 + (24 * i / 31.0), i % 4 == 0 ? 0 : 1e-3 * i, null, 30, null));
                }

                break;
            case "far":
                foreach (double r0 in new[] { 1e4, 1e6 })
                {
                    for (int i = 0; i < 20; i++)
                    {
                        Add(new RayRequest(0.9, r0, 80, -12 + (24 * (i % 5) / 4.0), -12 + (24 * (i / 5) / 3.0), 0, 20, null));
                    }
                }

                break;
            case "wide":
            {
                // The 2015 path's first frame (r0 = 600): most of its rays have b above PictureTolerance.ImpactScale, so
                // each lane has its own tolerance.
                SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 0, 25);
                var camera = new Camera(scene, 64, 48);
                settings = camera.Settings;
                var tolerances = new HashSet<double>();
                for (int y = 0; y < 48; y += 3)
                {
                    for (int x = 0; x < 64; x += 3)
                    {
                        RayStart start = camera.RayThrough(x + 0.5, y + 0.5).Start;
                        starts.Add(start);
                        bounds.Add(camera.Bounds(settings));
                        tolerances.Add(settings.ToleranceFor(start));
                    }
                }

                Assert.True(tolerances.Count > 100, $"only {tolerances.Count} tolerances");
                break;
            }

            default:
            {
                // Pixels of a frame of the 2015 path, at the picture's tolerance.
                SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 5000, 25);
                var camera = new Camera(scene, 64, 48);
                settings = camera.Settings;
                for (int y = 0; y < 48; y += 3)
                {
                    for (int x = 0; x < 64; x += 3)
                    {
                        starts.Add(camera.RayThrough(x + 0.5, y + 0.5).Start);
                        bounds.Add(camera.Bounds(settings));
                    }
                }

                break;
            }
        }

        return (starts.ToArray(), bounds.ToArray(), settings);
    }

    private static void AssertSameBits(in RayResult a, in RayResult b, string what)
    {
        Assert.True(
            a.Outcome == b.Outcome && a.Reason == b.Reason && a.Crossings == b.Crossings && a.Steps == b.Steps && a.RejectedSteps == b.RejectedSteps
            && a.RhsEvaluations == b.RhsEvaluations && Same(a.Theta, b.Theta) && Same(a.Phi, b.Phi) && Same(a.R, b.R) && Same(a.Drift, b.Drift) && Same(a.MinoTime, b.MinoTime),
            $"{what}: scalar {a}, packet {b}");
    }

    private static bool Same(double x, double y) => BitConverter.DoubleToInt64Bits(x) == BitConverter.DoubleToInt64Bits(y);
}
