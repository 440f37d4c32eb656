using System;
using GraviRayTrace.Numerics;

namespace GraviRayTrace.Rendering;

/// <summary>
/// Colours of thermal light: the Planck spectrum weighted with the CIE 1931 2-degree colour-matching
/// functions, in the multi-lobe Gaussian fit of Wyman, Sloan and Shirley (2013), "Simple Analytic
/// Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2), eq. 3; then XYZ to linear sRGB
/// (IEC 61966-2-1). Computed once into a table over log T, so shading a pixel costs a lookup.
/// </summary>
public sealed class Blackbody
{
    /// <summary>Lowest tabulated temperature, kelvin.</summary>
    public const double MinTemperature = 300;

    /// <summary>Highest tabulated temperature, kelvin.</summary>
    public const double MaxTemperature = 1e7;

    private const int TableSize = 2048;
    private static readonly Lazy<Blackbody> s_shared = new(() => new Blackbody());
    private readonly Rgb[] _chromaticity = new Rgb[TableSize];
    private readonly double _logMin = DetMath.Log(MinTemperature);
    private readonly double _logStep;

    private Blackbody()
    {
        _logStep = (DetMath.Log(MaxTemperature) - _logMin) / (TableSize - 1);
        for (int i = 0; i < TableSize; i++)
        {
            _chromaticity[i] = Compute(DetMath.Exp(_logMin + (i * _logStep)));
        }
    }

    /// <summary>Gets the shared table.</summary>
    public static Blackbody Shared => s_shared.Value;

    /// <summary>
    /// The colour of a blackbody at temperature T with its largest sRGB channel 1 (a chromaticity: brightness is
    /// the caller's), interpolated in log T; temperatures outside the table take its end colours.
    /// </summary>
    /// <param name="temperature">Kelvin.</param>
    /// <returns>The colour.</returns>
    public Rgb Colour(double temperature)
    {
        if (!(temperature > MinTemperature))
        {
            return _chromaticity[0];
        }

        double position = (DetMath.Log(temperature) - _logMin) / _logStep;
        if (position >= TableSize - 1)
        {
            return _chromaticity[TableSize - 1];
        }

        int i = (int)position;
        double f = position - i;
        return (_chromaticity[i] * (1 - f)) + (_chromaticity[i + 1] * f);
    }

    /// <summary>The CIE 1931 colour-matching functions at a wavelength (Wyman, Sloan and Shirley 2013, eq. 3).</summary>
    /// <param name="nanometres">Wavelength.</param>
    /// <returns>(x-bar, y-bar, z-bar).</returns>
    public static (double X, double Y, double Z) MatchingFunctions(double nanometres)
    {
        double l = nanometres;
        double x = (1.056 * Lobe(l, 599.8, 37.9, 31.0)) + (0.362 * Lobe(l, 442.0, 16.0, 26.7)) - (0.065 * Lobe(l, 501.1, 20.4, 26.2));
        double y = (0.821 * Lobe(l, 568.8, 46.9, 40.5)) + (0.286 * Lobe(l, 530.9, 16.3, 31.1));
        double z = (1.217 * Lobe(l, 437.0, 11.8, 36.0)) + (0.681 * Lobe(l, 459.0, 26.0, 13.8));
        return (x, y, z);
    }

    /// <summary>CIE XYZ of a blackbody at T (arbitrary scale), by the trapezoid rule over 360..830 nm in 1 nm steps.</summary>
    /// <param name="temperature">Kelvin.</param>
    /// <returns>(X, Y, Z).</returns>
    public static (double X, double Y, double Z) Xyz(double temperature)
    {
        // Planck: B(l, T) = 2hc^2 / l^5 / (exp(hc / (l k T)) - 1); hc/k = 1.438776877e7 nm K.
        const double SecondRadiation = 1.438776877e7;
        double sx = 0, sy = 0, sz = 0;
        for (int nm = 360; nm <= 830; nm++)
        {
            double l = nm;
            double planck = 1 / (l * l * l * l * l * (DetMath.Exp(SecondRadiation / (l * temperature)) - 1));
            double w = nm is 360 or 830 ? 0.5 : 1;
            (double x, double y, double z) = MatchingFunctions(l);
            sx += w * planck * x;
            sy += w * planck * y;
            sz += w * planck * z;
        }

        return (sx, sy, sz);
    }

    /// <summary>Linear sRGB from CIE XYZ (D65 white), IEC 61966-2-1.</summary>
    /// <param name="x">X.</param>
    /// <param name="y">Y.</param>
    /// <param name="z">Z.</param>
    /// <returns>Linear RGB, possibly outside [0, 1].</returns>
    public static Rgb FromXyz(double x, double y, double z) => new(
        (3.2406 * x) - (1.5372 * y) - (0.4986 * z),
        (-0.9689 * x) + (1.8758 * y) + (0.0415 * z),
        (0.0557 * x) - (0.2040 * y) + (1.0570 * z));

    private static Rgb Compute(double temperature)
    {
        (double x, double y, double z) = Xyz(temperature);
        Rgb rgb = FromXyz(x, y, z);

        // Out-of-gamut (very red or very blue) light: desaturate toward white rather than clip a channel below 0.
        double min = Math.Min(rgb.R, Math.Min(rgb.G, rgb.B));
        if (min < 0)
        {
            rgb = new Rgb(rgb.R - min, rgb.G - min, rgb.B - min);
        }

        double max = Math.Max(rgb.R, Math.Max(rgb.G, rgb.B));
        return rgb * (1 / max);
    }

    private static double Lobe(double l, double mu, double below, double above)
    {
        double t = (l - mu) / (l < mu ? below : above);
        return DetMath.Exp(-0.5 * t * t);
    }
}
