using System;
using System.IO;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

/// <summary>
/// Small renders against committed golden images (Data/golden), with the shipped textures. Set
/// GRAVIRAY_UPDATE_GOLDEN=1 to rewrite them after a deliberate change (and look at them before committing).
/// </summary>
public class GoldenImageTests
{
    // Renders are bit-identical on every machine; the tolerance only absorbs a deliberate, invisible change.
    private const int PerPixelManhattanThreshold = 6;
    private const double ImageThreshold = 0.001;

    public static TheoryData<string> Cases => new() { "default-high", "sky-only-medium", "blackbody-doppler-medium", "path-frame-low" };

    private static (SceneDescription Scene, RenderSettings Settings) Case(string name) => name switch
    {
        "default-high" => (new SceneDescription(), new RenderSettings(96, 72, QualityMode.High)),
        "sky-only-medium" => (new SceneDescription { Effects = Effects.Sky }, new RenderSettings(96, 72, QualityMode.Medium)),
        "blackbody-doppler-medium" => (new SceneDescription { ViewInclination = 86, Effects = Effects.Disc | Effects.Blackbody | Effects.Redshift | Effects.Beaming }, new RenderSettings(96, 72, QualityMode.Medium)),
        _ => (SceneGenerators.BuiltIn.Find("DefaultPath")!.Frame(new SceneDescription(), 4000, 25), new RenderSettings(96, 72, QualityMode.Low)),
    };

    [Theory]
    [MemberData(nameof(Cases))]
    public void RenderMatchesItsGoldenImage(string name)
    {
        (SceneDescription scene, RenderSettings settings) = Case(name);
        Texture sky = Texture.Load(Path.Combine(AppContext.BaseDirectory, "textures", "sky.png"));
        Texture disc = Texture.Load(Path.Combine(AppContext.BaseDirectory, "textures", "disc.png"));
        Frame frame = new FrameRenderer(scene, settings, sky, disc).Render();
        Assert.Equal(0, frame.Report.Undetermined);
        using Image<Rgb24> actual = FrameImage.ToImage(frame);
        string golden = Path.Combine(AppContext.BaseDirectory, "Data", "golden", name + ".png");
        if (Environment.GetEnvironmentVariable("GRAVIRAY_UPDATE_GOLDEN") == "1")
        {
            string source = Path.GetFullPath(Path.Combine(AppContext.BaseDirectory, "..", "..", "..", "Data", "golden", name + ".png"));
            actual.SaveAsPng(source);
            return;
        }

        Assert.True(File.Exists(golden), $"no golden image {golden}: run with GRAVIRAY_UPDATE_GOLDEN=1 once");
        using Image<Rgb24> expected = Image.Load<Rgb24>(golden);
        (double difference, int off, int worst) = TolerantImageComparer.Compare(expected, actual, PerPixelManhattanThreshold);
        Assert.True(difference <= ImageThreshold, $"{name}: {off} pixels off, worst {worst}, difference {difference:P3}");
    }
}
