using System;
using System.Collections.Generic;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

/// <summary>
/// The rays that break integrators: each must end well formed (no NaN, no undetermined at the default
/// budget) and its outcome and crossing count must not change under a 10x tighter tolerance.
/// </summary>
public class HardCaseTests
{
    private static IEnumerable<(double Alpha, double Beta)> ImagePlane(double half, int n)
    {
        for (int i = 0; i < n; i++)
        {
            for (int j = 0; j < n; j++)
            {
                yield return (-half + (2 * half * (i + 0.5) / n), -half + (2 * half * (j + 0.5) / n));
            }
        }
    }

    private static void AssertStableUnderTighterTolerance(double a, double r0, double inc, double alpha, double beta, double? discInner, double? discOuter, double tolerance = TraceSettings.DefaultTolerance)
    {
        RayResult result = Rays.Trace(a, r0, inc, alpha, beta, discInner, discOuter, tolerance);
        RayResult tight = Rays.Trace(a, r0, inc, alpha, beta, discInner, discOuter, tolerance / 10);
        Assert.Equal(tight.Outcome, result.Outcome);
        Assert.Equal(tight.Crossings, result.Crossings);
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(0.999)]
    [InlineData(-0.999)]
    [InlineData(0.9999)]
    [InlineData(-0.9999)]
    [InlineData(0.99999)]
    [InlineData(-0.99999)]
    public void ExtremeSpinsTraceCleanly(double a)
    {
        foreach ((double alpha, double beta) in ImagePlane(12, 12))
        {
            AssertStableUnderTighterTolerance(a, 1000, 80, alpha, beta, null, 20);
        }
    }

    [Theory]
    [InlineData(0.999)]
    [InlineData(0.99999)]
    [InlineData(0.3)]
    public void ReversingTheSpinMirrorsTheImage(double a)
    {
        // Kerr with (a, phi) is Kerr with (-a, -phi): the ray at -alpha of the other hole is the mirror ray.
        foreach ((double alpha, double beta) in ImagePlane(10, 6))
        {
            RayResult left = Rays.Trace(a, 1000, 70, alpha, beta, null, 20);
            RayResult right = Rays.Trace(-a, 1000, 70, -alpha, beta, null, 20);
            Assert.Equal(left.Outcome, right.Outcome);
            Assert.Equal(left.Crossings, right.Crossings);
            if (left.Outcome != RayOutcome.Horizon)
            {
                Assert.Equal(left.Theta, right.Theta, 1e-12);
                Assert.Equal(left.Phi, -right.Phi, 1e-12);
                Assert.Equal(left.R, right.R, 1e-12);
            }
        }
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(1e-4)]
    [InlineData(30.0)]
    [InlineData(90.0)]
    public void NorthAndSouthObserversAreMirrorImages(double inclination)
    {
        // theta -> pi - theta with beta -> -beta is a symmetry; inclination 180 is the mirror of 0.
        foreach ((double alpha, double beta) in ImagePlane(9, 6))
        {
            RayResult north = Rays.Trace(0.9, 1000, inclination, alpha, beta, null, 20);
            RayResult south = Rays.Trace(0.9, 1000, 180 - inclination, alpha, -beta, null, 20);
            Assert.Equal(north.Outcome, south.Outcome);
            Assert.Equal(north.Crossings, south.Crossings);
            if (north.Outcome == RayOutcome.Escaped)
            {
                Assert.Equal(north.Theta, Math.PI - south.Theta, 1e-12);
                Assert.Equal(north.Phi, south.Phi, 1e-12);
            }
        }
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(1e-4)]
    [InlineData(90.0)]
    [InlineData(180.0)]
    public void ObserversOnTheAxisAndInThePlaneTraceCleanly(double inclination)
    {
        foreach ((double alpha, double beta) in ImagePlane(12, 10))
        {
            AssertStableUnderTighterTolerance(0.9, 1000, inclination, alpha, beta, null, 20);
        }
    }

    [Fact]
    public void AnObserverNextToTheAxisSeesWhatTheAxisObserverSees()
    {
        // At 1e-4 degrees the sky differs from the axis observer's by about the observer's offset.
        foreach ((double alpha, double beta) in ImagePlane(12, 6))
        {
            RayResult onAxis = Rays.Trace(0.5, 1000, 0, 0, -Math.Sqrt((alpha * alpha) + (beta * beta)));
            RayResult nearAxis = Rays.Trace(0.5, 1000, 1e-4, 0, -Math.Sqrt((alpha * alpha) + (beta * beta)));
            Assert.Equal(onAxis.Outcome, nearAxis.Outcome);
            if (onAxis.Outcome == RayOutcome.Escaped)
            {
                Assert.True(Rays.AngleBetween(onAxis, nearAxis) < 1e-5);
            }
        }
    }

    [Theory]
    [InlineData(0.9, 80.0, 30.0)]
    [InlineData(0.9, 80.0, -7.0)]
    [InlineData(0.0, 45.0, 12.0)]
    [InlineData(0.99999, 60.0, -20.0)]
    public void RaysThroughAndNextToThePoleAreContinuous(double a, double inclination, double beta)
    {
        // alpha = 0 gives lambda = 0: the ray crosses the pole and phi jumps by pi. Rays next to it turn just
        // short of the pole and sweep phi by about pi; their asymptotic directions must agree.
        RayResult through = Rays.Trace(a, 1000, inclination, 0, beta);
        foreach (double alpha in new[] { 3e-16, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6 })
        {
            RayResult next = Rays.Trace(a, 1000, inclination, alpha, beta);
            Assert.Equal(through.Outcome, next.Outcome);
            Assert.Equal(through.Crossings, next.Crossings);
            if (through.Outcome == RayOutcome.Escaped)
            {
                Assert.True(Rays.AngleBetween(through, next) < 1e-5 + (10 * Math.Abs(alpha)), $"alpha {alpha}: {Rays.AngleBetween(through, next)}");
            }
        }
    }

    [Fact]
    public void ARolledCamerasRaysThatTurnARoundingErrorFromThePoleLandWhereTheirNeighboursDo()
    {
        // Rolled by 45 degrees, a square frame's diagonal pixels get a lambda that is a rounding error of 0: such a ray
        // turns 1e-16 rad from the pole, a turn no step can resolve (they ended in step underflow, drawn magenta).
        // Each must land where the ray 1e-7 to the same side of the pole does (8e-4 lambda apart in theta, 0.03 lambda
        // in phi, measured), on the same branch of the unwrapped phi.
        var camera = new Camera(new SceneDescription { CameraTilt = 45 }, 400, 400);
        TraceSettings settings = TraceSettings.Default;
        int found = 0;
        for (int y = 0; y < 400; y++)
        {
            for (int x = 0; x < 400; x++)
            {
                PixelRay ray = camera.RayThrough(x + 0.5, y + 0.5);
                PhotonConstants c = ray.Start.Constants;
                if (c.Lambda == 0 || Math.Abs(c.Lambda) > 1e-13 * Math.Sqrt(c.Eta + c.A2))
                {
                    continue;
                }

                found++;
                RayRequest request = camera.RequestFor(ray) with { Tolerance = 1e-10 };
                RayResult result = RayTracer.Trace(request, settings);
                RayResult twin = RayTracer.Trace(request with { Alpha = Math.Sign(ray.Alpha) * 1e-7 }, settings);
                Assert.Equal(twin.Outcome, result.Outcome);
                Assert.Equal(twin.Crossings, result.Crossings);
                if (twin.Outcome == RayOutcome.Escaped)
                {
                    Assert.True(Math.Abs(twin.Theta - result.Theta) < 1e-8 && Math.Abs(twin.Phi - result.Phi) < 1e-8, $"pixel ({x}, {y}), lambda {c.Lambda:R}: {result} against {twin}");
                }
            }
        }

        Assert.InRange(found, 1, 2000);
    }

    [Theory]
    [InlineData(1e4)]
    [InlineData(1e6)]
    [InlineData(10.0)]
    [InlineData(25.0)]
    public void FarAndCloseObserversTraceCleanly(double r0)
    {
        double half = r0 < 100 ? 0.4 * r0 : 12;
        foreach ((double alpha, double beta) in ImagePlane(half, 10))
        {
            var request = new RayRequest(0.9, r0, 70, alpha, beta, 3, 20);
            if (request.Validate(TraceSettings.Default) is not null)
            {
                continue; // no photon at r0 with these constants (only close observers have such points)
            }

            AssertStableUnderTighterTolerance(0.9, r0, 70, alpha, beta, 3, 20);
        }
    }

    [Theory]
    [InlineData(1e-3)]
    [InlineData(1e-12)]
    public void VeryLooseAndVeryTightTolerancesTraceCleanly(double tolerance)
    {
        foreach ((double alpha, double beta) in ImagePlane(12, 8))
        {
            RayResult result = Rays.Trace(0.9, 1000, 80, alpha, beta, null, 20, tolerance);
            RayResult reference = Rays.Trace(0.9, 1000, 80, alpha, beta, null, 20, 1e-13);
            if (result.Outcome == RayOutcome.Escaped && reference.Outcome == RayOutcome.Escaped)
            {
                Assert.True(Rays.AngleBetween(result, reference) < 1000 * tolerance);
            }
        }
    }

    [Theory]
    [InlineData(0.9, 80.0, -6.0, -4.0)]
    [InlineData(0.9, 80.0, 2.0, 5.5)]
    [InlineData(0.0, 60.0, 7.0, 1.0)]
    public void DiscHitsJustInsideTheEdgesAreHitsAndJustOutsideAreCrossings(double a, double inc, double alpha, double beta)
    {
        // The crossing radius does not depend on where the disc ends, so a disc edge a hair either side of it
        // decides the outcome: the event is found to full precision, not by stepping past it.
        RayResult open = Rays.Trace(a, 1000, inc, alpha, beta, 0, 1e9);
        Assert.Equal(RayOutcome.Disc, open.Outcome);
        double r = open.R;
        RayResult insideOuter = Rays.Trace(a, 1000, inc, alpha, beta, 0, r * (1 + 1e-12));
        RayResult outsideOuter = Rays.Trace(a, 1000, inc, alpha, beta, 0, r * (1 - 1e-12));
        RayResult insideInner = Rays.Trace(a, 1000, inc, alpha, beta, r * (1 - 1e-12), 1e9);
        RayResult outsideInner = Rays.Trace(a, 1000, inc, alpha, beta, r * (1 + 1e-12), 1e9);
        Assert.Equal(RayOutcome.Disc, insideOuter.Outcome);
        Assert.Equal(r, insideOuter.R);
        Assert.Equal(RayOutcome.Disc, insideInner.Outcome);
        Assert.Equal(r, insideInner.R);
        Assert.True(outsideOuter.Outcome != RayOutcome.Disc || outsideOuter.Crossings > open.Crossings);
        Assert.True(outsideInner.Outcome != RayOutcome.Disc || outsideInner.Crossings > open.Crossings);

        // And the hit radius is right: it agrees with a much tighter integration.
        RayResult tight = Rays.Trace(a, 1000, inc, alpha, beta, 0, 1e9, 1e-13);
        Assert.Equal(tight.R, r, 1e-7 * r);
    }

    [Theory]
    [InlineData(1e-4)]
    [InlineData(1e-7)]
    [InlineData(0.05)]
    public void CrossingsNextToAPolarTurningPointAreAllCounted(double beta)
    {
        // An in-plane observer with small beta: eta = beta^2, and the ray oscillates about the equator with an
        // amplitude of about beta / sqrt(lambda^2 - a^2), crossing it every half Mino-time polar period,
        // however small the amplitude is against the tolerance.
        double a = 0.9, alpha = 7;
        RayResult result = Rays.Trace(a, 1000, 90, alpha, beta);
        Assert.Equal(RayOutcome.Escaped, result.Outcome);
        var photon = PhotonConstants.FromImagePlane(a, 1, 0, alpha, beta);
        double halfPeriod = photon.MinoPolarPeriod() / 2;
        double expected = result.MinoTime / halfPeriod;
        Assert.True(Math.Abs(result.Crossings - Math.Floor(expected)) <= (Math.Abs(expected - Math.Round(expected)) < 1e-3 ? 1 : 0), $"{result.Crossings} crossings, {expected} half periods");
        Assert.True(result.Crossings >= 1);
        AssertStableUnderTighterTolerance(a, 1000, 90, alpha, beta, null, null);
    }

    [Fact]
    public void AnEquatorialRayNeverCountsCrossingsAndMeetsTheDiscAtItsEdge()
    {
        RayResult free = Rays.Trace(0.9, 1000, 90, 8, 0);
        Assert.Equal(RayOutcome.Escaped, free.Outcome);
        Assert.Equal(0, free.Crossings);
        Assert.Equal(Math.PI / 2, free.Theta, 1e-12);

        RayResult withDisc = Rays.Trace(0.9, 1000, 90, 8, 0, null, 20);
        Assert.Equal(RayOutcome.Disc, withDisc.Outcome);
        Assert.Equal(20, withDisc.R, 1e-9);
    }
}
