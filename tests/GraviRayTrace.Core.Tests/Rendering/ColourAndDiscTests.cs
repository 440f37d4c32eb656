using System;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class ColourAndDiscTests
{
    [Theory]
    [InlineData(2856.0, 0.44757, 0.40745)] // CIE standard illuminant A is defined as a 2856 K blackbody (ISO 10526)
    [InlineData(6504.0, 0.3135, 0.3237)] // the Planckian locus near D65's correlated colour temperature
    public void BlackbodyChromaticityMatchesThePlanckianLocus(double temperature, double x, double y)
    {
        (double bx, double by, double bz) = Blackbody.Xyz(temperature);
        double sum = bx + by + bz;
        // The analytic colour-matching fit is good to about 1% in chromaticity.
        Assert.Equal(x, bx / sum, 0.004);
        Assert.Equal(y, by / sum, 0.004);
    }

    [Fact]
    public void BlackbodyColoursGoFromRedToBlue()
    {
        Rgb red = Blackbody.Shared.Colour(2500), white = Blackbody.Shared.Colour(6500), blue = Blackbody.Shared.Colour(30000);
        Assert.True(red.R > red.G && red.G > red.B);
        Assert.True(white.R > 0.85 && white.G > 0.85 && white.B > 0.85);
        Assert.True(blue.B > blue.R);
    }

    [Theory]
    [InlineData(4.0)]
    [InlineData(6.0)]
    [InlineData(12.0)]
    [InlineData(100.0)]
    public void SchwarzschildShiftSeenFromTheAxisIsSqrtOneMinusThreeOverR(double r)
    {
        // Emitter on a circular orbit at r, photon with L = 0 (observer far away on the axis): g = 1/u^t = sqrt(1 - 3/r).
        var disc = new DiscPhysics(0, counterRotating: false);
        Assert.Equal(Math.Sqrt(1 - (3 / r)), disc.Shift(r, 1, 0), 1e-14);
    }

    [Fact]
    public void TheWholePipelineGivesTheSchwarzschildAxisShift()
    {
        // A camera far away near the axis: its pixels' photons have L ~ 0 and E ~ 1, so the shift of the disc point
        // each one hits must be sqrt(1 - 3/r) to the accuracy of the camera's distance.
        var scene = new SceneDescription { Spin = 0, ViewDistance = 1e6, ViewInclination = 0, FieldOfView = 0.0015, Effects = Effects.Disc };
        var camera = new Camera(scene, 8, 8);
        var disc = new DiscPhysics(0, false);
        int hits = 0;
        for (int j = 0; j < 8; j++)
        {
            for (int i = 0; i < 8; i++)
            {
                PixelRay ray = camera.RayThrough(i + 0.5, j + 0.5);
                RayResult result = RayTracer.Trace(ray.Start, camera.Bounds(TraceSettings.Default), TraceSettings.Default);
                if (result.Outcome == RayOutcome.Disc)
                {
                    hits++;
                    Assert.Equal(Math.Sqrt(1 - (3 / result.R)), disc.Shift(result.R, ray.Energy, ray.AngularMomentum), 1e-5);
                }
            }
        }

        Assert.True(hits > 10);
    }

    [Theory]
    [InlineData(0.0)]
    [InlineData(0.9)]
    [InlineData(-0.5)]
    public void NovikovThorneFluxVanishesAtTheIscoAndTendsToTheNewtonianProfile(double a)
    {
        var disc = new DiscPhysics(a, false);
        Assert.Equal(0, disc.RelativeTemperature(disc.Isco));
        Assert.True(disc.Flux(disc.Isco * 1.001) > 0);
        Assert.Equal(0, disc.Flux(disc.Isco), 1e-12);

        // Far out the relativistic flux becomes 3 Mdot / (8 pi r^3) (1 - sqrt(r_in/r)) up to a constant (Page and
        // Thorne 1974); the logarithmic terms of the bracket fade only as ln(x)/x, x = sqrt(r), so look far out.
        double Ratio(double r) => disc.Flux(r) * r * r * r / (1 - Math.Sqrt(disc.Isco / r));
        Assert.Equal(1, Ratio(4e8) / Ratio(1e8), 2e-3);
        Assert.True(Math.Abs((Ratio(4e8) / Ratio(1e8)) - 1) < Math.Abs((Ratio(4000) / Ratio(1000)) - 1));
        double peak = 0;
        for (double r = disc.Isco; r < 100; r += 0.01)
        {
            peak = Math.Max(peak, disc.RelativeTemperature(r));
        }

        Assert.Equal(1, peak, 1e-3);
    }

    [Fact]
    public void ProgradeDiscOrbitsFollowTheHole()
    {
        Assert.True(new DiscPhysics(0.9, false).AngularVelocity(10) > 0);
        Assert.True(new DiscPhysics(-0.9, false).AngularVelocity(10) < 0);
        Assert.True(new DiscPhysics(0.9, true).AngularVelocity(10) < 0);
        Assert.Equal(GraviRayTrace.Spacetime.Kerr.Isco(0.9, false), new DiscPhysics(0.9, true).Isco);
    }

    [Fact]
    public void TheRootsGiveThePerceptualDifferenceBitForBit()
    {
        // High's edge pass compares colours by their roots, taken once a pixel: it must mark exactly what
        // PerceptualDifference marks, negative and zero channels (counted as 0) included.
        var random = new Random(7);
        double Channel() => random.Next(8) switch
        {
            0 => 0,
            1 => -random.NextDouble(),
            2 => random.NextDouble() * 1e-12,
            _ => random.NextDouble() * 4,
        };

        for (int i = 0; i < 20000; i++)
        {
            var a = new Rgb(Channel(), Channel(), Channel());
            var b = new Rgb(Channel(), Channel(), Channel());
            Assert.Equal(BitConverter.DoubleToInt64Bits(a.PerceptualDifference(b)), BitConverter.DoubleToInt64Bits(a.Roots().MaxDifference(b.Roots())));
            Assert.Equal(BitConverter.DoubleToInt64Bits(a.PerceptualDifference(b)), BitConverter.DoubleToInt64Bits(b.Roots().MaxDifference(a.Roots())));
        }
    }

    [Fact]
    public void TheRootsOfASpanAreEachColoursRootsBitForBit()
    {
        // The edge pass takes a row's roots in vectors: every length (the scalar tail too) and every kind of channel,
        // NaN, infinities, negative zero and subnormals included, must give Roots()' bits.
        var random = new Random(11);
        double Channel() => random.Next(10) switch
        {
            0 => 0,
            1 => -0.0,
            2 => -random.NextDouble(),
            3 => random.NextDouble() * 1e-310,
            4 => double.NaN,
            5 => random.Next(2) == 0 ? double.PositiveInfinity : double.NegativeInfinity,
            _ => random.NextDouble() * 4,
        };

        for (int length = 0; length <= 41; length++)
        {
            var colours = new Rgb[length];
            for (int i = 0; i < length; i++)
            {
                colours[i] = new Rgb(Channel(), Channel(), Channel());
            }

            var roots = new Rgb[length];
            Rgb.Roots(colours, roots);
            for (int i = 0; i < length; i++)
            {
                Rgb one = colours[i].Roots();
                Assert.Equal(BitConverter.DoubleToInt64Bits(one.R), BitConverter.DoubleToInt64Bits(roots[i].R));
                Assert.Equal(BitConverter.DoubleToInt64Bits(one.G), BitConverter.DoubleToInt64Bits(roots[i].G));
                Assert.Equal(BitConverter.DoubleToInt64Bits(one.B), BitConverter.DoubleToInt64Bits(roots[i].B));
            }
        }
    }
}
