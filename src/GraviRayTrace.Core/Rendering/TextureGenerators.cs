using System;
using System.Collections.Generic;
using System.Globalization;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Rendering;

/// <summary>A catalogue star.</summary>
/// <param name="RightAscension">Degrees.</param>
/// <param name="Declination">Degrees.</param>
/// <param name="Magnitude">Visual magnitude.</param>
/// <param name="ColourIndex">B-V.</param>
public readonly record struct Star(double RightAscension, double Declination, double Magnitude, double ColourIndex);

/// <summary>
/// The shipped textures, made by deterministic code from data we may ship: the sky from a star catalogue
/// (textures/catalogue, Hipparcos-derived, BSD-3-Clause), the disc from a seeded procedural pattern.
/// </summary>
public static class TextureGenerators
{
    /// <summary>The most bytes a catalogue may hold (the shipped one is about 1.5 MB).</summary>
    public const long MaxCatalogueBytes = 64L << 20;

    /// <summary>Reads the catalogue CSV (hip, ra, dec, mag, bv; lines starting with # are comments).</summary>
    /// <param name="path">The file: a regular file of at most <see cref="MaxCatalogueBytes"/>.</param>
    /// <returns>The stars.</returns>
    /// <exception cref="FormatException">A line is not a star.</exception>
    /// <exception cref="IO.FileProblemException">Not a regular file, or too large.</exception>
    public static IReadOnlyList<Star> ReadCatalogue(string path)
    {
        var stars = new List<Star>();
        int number = 0;
        string text = new System.Text.UTF8Encoding(false).GetString(IO.FileKinds.ReadBounded(path, MaxCatalogueBytes));
        foreach (string raw in text.Split('\n'))
        {
            string line = raw.TrimEnd('\r');
            number++;
            if (line.Length == 0 || line[0] == '#' || line.StartsWith("hip,", StringComparison.Ordinal))
            {
                continue;
            }

            string[] f = line.Split(',');
            if (f.Length != 5
                || !double.TryParse(f[1], NumberStyles.Float, CultureInfo.InvariantCulture, out double ra)
                || !double.TryParse(f[2], NumberStyles.Float, CultureInfo.InvariantCulture, out double dec)
                || !double.TryParse(f[3], NumberStyles.Float, CultureInfo.InvariantCulture, out double mag)
                || !double.TryParse(f[4], NumberStyles.Float, CultureInfo.InvariantCulture, out double bv))
            {
                throw new FormatException($"{path}:{number}: expected hip,ra,dec,mag,bv");
            }

            stars.Add(new Star(ra, dec, mag, bv));
        }

        return stars;
    }

    /// <summary>Effective temperature from B-V (Ballesteros 2012, EPL 97, 34008, eq. 14).</summary>
    /// <param name="bv">B-V colour index.</param>
    /// <returns>Kelvin.</returns>
    public static double StarTemperature(double bv) => 4600 * ((1 / ((0.92 * bv) + 1.7)) + (1 / ((0.92 * bv) + 0.62)));

    /// <summary>
    /// An equirectangular sky (x = RA / 360 w, y = (90 - dec) / 180 h, so the celestial north pole is theta = 0):
    /// each star a small Gaussian in its blackbody colour, peak brightness 10^(-0.2 (m + 1.46)) (Sirius 1, magnitude 8
    /// about 0.013: a gentler law than flux, so faint stars stay visible in 8 bits), wider for bright stars, and
    /// stretched by 1/sin(theta) across so it stays round on the sphere.
    /// </summary>
    /// <param name="stars">The catalogue.</param>
    /// <param name="width">Width (height is half of it).</param>
    /// <returns>The texture.</returns>
    public static Texture Sky(IReadOnlyList<Star> stars, int width)
    {
        ArgumentNullException.ThrowIfNull(stars);
        int height = width / 2;
        var sky = new Rgb[width * height];
        Blackbody blackbody = Blackbody.Shared;
        foreach (Star star in stars)
        {
            double x = ((star.RightAscension % 360) + 360) % 360 / 360 * width;
            double y = (90 - star.Declination) / 180 * height;
            double brightness = DetMath.Pow(10, -0.2 * (star.Magnitude + 1.46));
            Rgb colour = blackbody.Colour(StarTemperature(star.ColourIndex)) * brightness;
            double sigma = 0.55 + (0.1 * Math.Max(0, 4 - star.Magnitude));
            (double sinTheta, double _) = DetMath.SinCos(y / height * Math.PI);
            double sigmaX = sigma / Math.Max(sinTheta, 0.02);
            int rx = (int)Math.Ceiling(3 * sigmaX), ry = (int)Math.Ceiling(3 * sigma);
            int cx = (int)Math.Floor(x), cy = (int)Math.Floor(y);
            for (int j = cy - ry; j <= cy + ry; j++)
            {
                if (j < 0 || j >= height)
                {
                    continue;
                }

                double dy = (j + 0.5 - y) / sigma;
                for (int i = cx - rx; i <= cx + rx; i++)
                {
                    double dx = (i + 0.5 - x) / sigmaX;
                    double weight = DetMath.Exp(-0.5 * ((dx * dx) + (dy * dy)));
                    int wrapped = ((i % width) + width) % width;
                    sky[(j * width) + wrapped] += colour * weight;
                }
            }
        }

        return Texture.FromLinear(width, height, sky);
    }

    /// <summary>
    /// A disc texture (x: azimuth, one turn; y: radius from the inner edge at the top to the outer at the bottom):
    /// hot white-yellow inside fading to dim red outside, with spiral streaks that wrap round seamlessly and a
    /// seeded value noise; the same bytes on every machine.
    /// </summary>
    /// <param name="width">Width (azimuth).</param>
    /// <param name="height">Height (radius).</param>
    /// <returns>The texture.</returns>
    public static Texture Disc(int width, int height)
    {
        var texels = new Rgb[width * height];
        var inner = new Rgb(1.0, 0.92, 0.75);
        var middle = new Rgb(0.95, 0.5, 0.16);
        var outer = new Rgb(0.35, 0.09, 0.03);
        for (int j = 0; j < height; j++)
        {
            double v = (j + 0.5) / height;
            Rgb baseColour = v < 0.5 ? (inner * (1 - (2 * v))) + (middle * (2 * v)) : (middle * (2 - (2 * v))) + (outer * ((2 * v) - 1));
            baseColour *= 1 - (0.55 * v);
            for (int i = 0; i < width; i++)
            {
                double u = (i + 0.5) / width;
                double streak = 0;
                for (int k = 1; k <= 4; k++)
                {
                    // Integer azimuthal frequencies keep the pattern periodic; the radial twist makes it a spiral.
                    (double s, double _) = DetMath.SinCos(2 * Math.PI * ((k * 3 * u) + (v * (2.5 + k)) + (0.17 * k)));
                    streak += s / k;
                }

                double noise = ValueNoise(i, j, width, 16) * 0.6 + ValueNoise(i, j, width, 4) * 0.4;
                double intensity = 0.72 + (0.16 * streak / 2.1) + (0.22 * (noise - 0.5));
                texels[(j * width) + i] = baseColour * Math.Clamp(intensity, 0, 1.3);
            }
        }

        return Texture.FromLinear(width, height, texels);
    }

    /// <summary>Bilinear value noise on a lattice of <paramref name="cell"/> texels, periodic in x over the width.</summary>
    private static double ValueNoise(int x, int y, int width, int cell)
    {
        int cellsX = Math.Max(1, width / cell);
        double fx = (x + 0.5) / cell, fy = (y + 0.5) / cell;
        int x0 = (int)Math.Floor(fx), y0 = (int)Math.Floor(fy);
        double tx = fx - x0, ty = fy - y0;
        tx = tx * tx * (3 - (2 * tx));
        ty = ty * ty * (3 - (2 * ty));
        double Lattice(int i, int j) => Hash(((i % cellsX) + cellsX) % cellsX, j);
        double top = (Lattice(x0, y0) * (1 - tx)) + (Lattice(x0 + 1, y0) * tx);
        double bottom = (Lattice(x0, y0 + 1) * (1 - tx)) + (Lattice(x0 + 1, y0 + 1) * tx);
        return (top * (1 - ty)) + (bottom * ty);
    }

    /// <summary>A lattice value in [0, 1) from an integer hash (the 32-bit finaliser of MurmurHash3).</summary>
    private static double Hash(int i, int j)
    {
        uint h = unchecked(((uint)i * 0x9E3779B1u) ^ ((uint)j * 0x85EBCA77u) ^ 0x27D4EB2Fu);
        h ^= h >> 16;
        h = unchecked(h * 0x85EBCA6Bu);
        h ^= h >> 13;
        h = unchecked(h * 0xC2B2AE35u);
        h ^= h >> 16;
        return h / 4294967296.0;
    }
}
