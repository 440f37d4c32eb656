using System;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Rendering;

/// <summary>
/// Turns a traced ray into a colour. Each effect is one stage, and a stage that is off is never entered:
/// no frequency shift is computed without redshift or beaming, no disc lookup without a disc.
/// </summary>
/// <remarks>
/// Documented colours: the shadow (horizon) is black; an undetermined ray is magenta (1, 0, 1), counted and
/// reported with a command that re-traces it. Redshift on a textured disc tints its colour by the ratio of the
/// blackbody colours at g * 6500 K and 6500 K (white light seen shifted by g); on the blackbody disc it shifts
/// the temperature, T_observed = g T. Beaming multiplies the disc's intensity by g^4.
/// </remarks>
public sealed class Shader
{
    private const double WhitePoint = 6500;
    private readonly Texture? _sky;
    private readonly Texture? _disc;
    private readonly DiscPhysics? _physics;

    // Only a scene whose colours need thermal light builds the shared table (400 ms, on first use in a process):
    // the others pay nothing for it.
    private readonly Blackbody? _blackbody;
    private readonly Effects _effects;
    private readonly double _azimuth;
    private readonly double _inner;
    private readonly double _outer;
    private readonly double _temperature;
    private readonly Rgb _white;

    /// <summary>Creates the shader of a scene.</summary>
    /// <param name="scene">The scene.</param>
    /// <param name="camera">Its camera.</param>
    /// <param name="sky">The sky texture (used with <see cref="Effects.Sky"/>).</param>
    /// <param name="disc">The disc texture (used with <see cref="Effects.Disc"/> unless blackbody).</param>
    public Shader(SceneDescription scene, Camera camera, Texture? sky, Texture? disc)
    {
        ArgumentNullException.ThrowIfNull(scene);
        ArgumentNullException.ThrowIfNull(camera);
        _effects = scene.Effects;
        if ((_effects & Effects.Sky) != 0 && sky is null)
        {
            throw new ArgumentException("the sky effect needs a sky texture", nameof(sky));
        }

        bool discOn = (_effects & Effects.Disc) != 0;
        if (discOn && (_effects & Effects.Blackbody) == 0 && disc is null)
        {
            throw new ArgumentException("a textured disc needs a disc texture", nameof(disc));
        }

        _sky = sky;
        _disc = disc;
        _azimuth = camera.Azimuth;
        _inner = camera.DiscInner;
        _outer = scene.DiscOuter;
        _temperature = scene.DiscTemperature;
        if ((_effects & (Effects.Blackbody | Effects.Redshift)) != 0)
        {
            _blackbody = Blackbody.Shared;
            _white = _blackbody.Colour(WhitePoint);
        }

        bool needsPhysics = discOn && (_effects & (Effects.Redshift | Effects.Beaming | Effects.Blackbody)) != 0;
        _physics = needsPhysics ? new DiscPhysics(camera.Metric, scene.CounterRotatingDisc) : null;
    }

    /// <summary>The colour of a traced pixel ray.</summary>
    /// <param name="ray">The pixel's ray.</param>
    /// <param name="result">Its end.</param>
    /// <returns>Linear RGB.</returns>
    public Rgb Shade(in PixelRay ray, in RayResult result) => result.Outcome switch
    {
        RayOutcome.Escaped => (_effects & Effects.Sky) != 0 ? _sky!.Sky(result.Theta, _azimuth - result.Phi) : Rgb.Black,
        RayOutcome.Disc => ShadeDisc(ray, result),
        RayOutcome.Horizon => Rgb.Black,
        _ => Rgb.Undetermined,
    };

    /// <summary>
    /// The colour of a ray through a translucent disc: what it ends on, with each crossing laid over it from the
    /// farthest to the nearest, as the 2015 program did. A crossing of colour c and HSL lightness L (of its sRGB
    /// codes) gives c + (1 - L) * behind: a bright part of the disc hides what is behind it, a dark one lets it
    /// through. (2015 also subtracted 20/255 from c and stretched by 255/205, in 8-bit sRGB; here the disc's
    /// colour is kept, in linear light.)
    /// </summary>
    /// <param name="ray">The camera ray.</param>
    /// <param name="result">Its end.</param>
    /// <param name="crossings">Its disc crossings, nearest first.</param>
    /// <returns>The colour.</returns>
    public Rgb Shade(in PixelRay ray, in RayResult result, in DiscCrossings crossings)
    {
        Rgb colour = Shade(ray, result);
        if (result.Outcome == RayOutcome.Undetermined)
        {
            return colour;
        }

        for (int i = crossings.Count - 1; i >= 0; i--)
        {
            Rgb disc = DiscColour(ray, crossings.R(i), crossings.Phi(i));
            double max = Math.Max(disc.R, Math.Max(disc.G, disc.B)), min = Math.Min(disc.R, Math.Min(disc.G, disc.B));
            double lightness = (Srgb.ToCode(max) + Srgb.ToCode(min)) / 510.0;
            colour = disc + (colour * (1 - lightness));
        }

        return colour;
    }

    private Rgb ShadeDisc(in PixelRay ray, in RayResult result) => DiscColour(ray, result.R, result.Phi);

    private Rgb DiscColour(in PixelRay ray, double r, double phi)
    {
        bool shifted = (_effects & (Effects.Redshift | Effects.Beaming)) != 0;
        double g = shifted ? _physics!.Shift(r, ray.Energy, ray.AngularMomentum) : 1;
        bool redshift = (_effects & Effects.Redshift) != 0;
        double beaming = (_effects & Effects.Beaming) != 0 ? g * g * g * g : 1;

        if ((_effects & Effects.Blackbody) != 0)
        {
            double relative = _physics!.RelativeTemperature(r);
            if (relative <= 0)
            {
                return Rgb.Black;
            }

            double t = _temperature * relative * (redshift ? g : 1);
            double intensity = relative * relative * relative * relative * beaming;
            return _blackbody!.Colour(t) * intensity;
        }

        Rgb colour = _disc!.Disc(r, _azimuth - phi, _inner, _outer);
        if (redshift)
        {
            Rgb tint = _blackbody!.Colour(g * WhitePoint);
            colour *= new Rgb(tint.R / _white.R, tint.G / _white.G, tint.B / _white.B);
        }

        return colour * beaming;
    }
}
