using System;
using System.IO;
using BenchmarkDotNet.Attributes;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// Whole frames of the default scene (spin 0.9, camera at r = 30, inclination 80, disc ISCO..20, sky and disc),
/// High quality, on all cores: 640 x 480 and the 2015 film's 1600 x 1200.
/// </summary>
[MemoryDiagnoser]
public class RenderBenchmarks
{
    private Texture _sky = null!;
    private Texture _disc = null!;

    [Params(640, 1600)]
    public int Width { get; set; }

    [GlobalSetup]
    public void Setup() => (_sky, _disc) = Textures.Load();

    [Benchmark]
    public Frame DefaultSceneHigh() =>
        new FrameRenderer(new SceneDescription { Tolerance = TraceSettings.DefaultTolerance }, new RenderSettings(Width, Width * 3 / 4, QualityMode.High), _sky, _disc).Render();
}

/// <summary>What each effect costs switched on alone: a 320 x 240 Medium frame of the default camera.</summary>
[MemoryDiagnoser]
public class EffectBenchmarks
{
    private Texture _sky = null!;
    private Texture _disc = null!;

    [Params("none", "sky", "disc", "disc,redshift", "disc,beaming", "disc,blackbody", "sky,disc,redshift,beaming,blackbody")]
    public string Effects { get; set; } = "none";

    [GlobalSetup]
    public void Setup() => (_sky, _disc) = Textures.Load();

    [Benchmark]
    public Frame Frame()
    {
        if (!EffectNames.TryParse(Effects, out GraviRayTrace.Scenes.Effects effects, out string? error))
        {
            throw new ArgumentException(error);
        }

        return new FrameRenderer(new SceneDescription { Effects = effects, Tolerance = TraceSettings.DefaultTolerance }, new RenderSettings(320, 240, QualityMode.Medium), _sky, _disc).Render();
    }
}

internal static class Textures
{
    public static (Texture Sky, Texture Disc) Load()
    {
        for (DirectoryInfo? d = new(AppContext.BaseDirectory); d is not null; d = d.Parent)
        {
            string sky = Path.Combine(d.FullName, "textures", "sky.png");
            if (File.Exists(sky))
            {
                return (Texture.Load(sky), Texture.Load(Path.Combine(d.FullName, "textures", "disc.png")));
            }
        }

        throw new FileNotFoundException("textures/sky.png not found above " + AppContext.BaseDirectory);
    }
}
