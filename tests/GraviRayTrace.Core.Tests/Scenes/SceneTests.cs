using System;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Tests.Scenes;

public class SceneTests
{
    [Fact]
    public void DefaultPathStartsAndEndsWhereThe2015FilmDid()
    {
        ISceneGenerator path = SceneGenerators.BuiltIn.Find("DefaultPath")!;
        var baseScene = new SceneDescription();
        SceneDescription first = path.Frame(baseScene, 0, 25);
        Assert.Equal(600, first.ViewDistance);
        Assert.Equal(0, first.ViewAngle);
        Assert.Equal(84, first.ViewInclination, 1e-12);
        Assert.Equal((24.0 / 500 * 600) + 3.2, first.CameraAperture, 1e-12);
        Assert.Equal(8, first.CameraTilt, 1e-12);
        Assert.Equal(0, first.CameraYaw, 1e-12);
        Assert.Null(first.FieldOfView);

        int frames = path.FrameCount(25);
        Assert.Equal(5682, frames); // 575 / 2.53 s at 25 fps: about four minutes of film
        SceneDescription last = path.Frame(baseScene, frames - 1, 25);
        Assert.InRange(last.ViewDistance, 25, 25.2);
        Assert.Equal(1, last.CameraYaw, 1e-2);
        Assert.Equal(87, last.ViewInclination, 0.1);
        Assert.Null(GraviRayTrace.Rendering.Parameters.Validate(last));
        Assert.Throws<ArgumentOutOfRangeException>(() => path.Frame(baseScene, frames, 25));
    }

    [Fact]
    public void DefaultPathFollowsItsFormulaMidway()
    {
        SceneDescription s = SceneGenerators.BuiltIn.Find("DefaultPath")!.Frame(new SceneDescription(), 2500, 25);
        double t = 100, r = 600 - (2.53 * t), phi = 3 * t, calm = Math.Pow((600 - r) / 575, 20);
        Assert.Equal(r, s.ViewDistance, 1e-12);
        Assert.Equal(phi, s.ViewAngle, 1e-12);
        Assert.Equal(84 + (8 * Math.Sin(phi * Math.PI / 180) * (1 - calm)) + (3 * calm), s.ViewInclination, 1e-12);
        Assert.Equal(8 * Math.Cos(phi * Math.PI / 180) * (1 - calm), s.CameraTilt, 1e-12);
        Assert.Equal(calm, s.CameraYaw, 1e-12);
    }

    [Theory]
    [InlineData("GraviRayTraceSharp.Scene.DefaultPathSceneGenerator, GraviRayTraceSharp")]
    [InlineData("GraviRayTrace.Scenes.DefaultPathSceneGenerator")]
    [InlineData("defaultpath")]
    [InlineData(" DefaultPath ")]
    public void GeneratorsAreFoundByTheir2015AndOwnNames(string name)
    {
        Assert.IsType<DefaultPathSceneGenerator>(SceneGenerators.BuiltIn.Find(name));
    }

    [Fact]
    public void UnknownGeneratorsAreNotFound() => Assert.Null(SceneGenerators.BuiltIn.Find("Spiral"));

    [Fact]
    public void AddedGeneratorsBelongToTheirSetNotToTheProcess()
    {
        SceneGenerators mine = SceneGenerators.BuiltIn.With(new NamedGenerator("Spiral"));
        Assert.IsType<NamedGenerator>(mine.Find(" spiral "));
        Assert.IsType<DefaultPathSceneGenerator>(mine.Find("DefaultPath"));
        Assert.Null(SceneGenerators.BuiltIn.Find("Spiral"));
        Assert.Equal(SceneGenerators.BuiltIn.All.Count + 1, mine.All.Count);
    }

    private sealed class NamedGenerator(string name) : ISceneGenerator
    {
        public string Name => name;

        public System.Collections.Generic.IReadOnlyList<string> Aliases => [];

        public int FrameCount(double fps) => 1;

        public SceneDescription Frame(SceneDescription baseScene, int frame, double fps) => baseScene;
    }

    [Theory]
    [InlineData("sky,disc", Effects.Sky | Effects.Disc)]
    [InlineData("none", Effects.None)]
    [InlineData("Disc, Redshift ,beaming,blackbody", Effects.Disc | Effects.Redshift | Effects.Beaming | Effects.Blackbody)]
    public void EffectListsParse(string text, Effects expected)
    {
        Assert.True(EffectNames.TryParse(text, out Effects effects, out _));
        Assert.Equal(expected, effects);
        Assert.True(EffectNames.TryParse(EffectNames.Format(effects), out Effects again, out _));
        Assert.Equal(effects, again);
    }

    [Fact]
    public void UnknownEffectsAreNamed()
    {
        Assert.False(EffectNames.TryParse("sky,glow", out _, out string? error));
        Assert.Contains("glow", error);
    }

    [Theory]
    [InlineData("Spin", "spin")]
    [InlineData("ViewDistance", "distance")]
    [InlineData("ViewInclination", "inclination")]
    [InlineData("FieldOfView", "fov")]
    [InlineData("DiscInner", "discInner")]
    public void BadScenesNameTheirField(string field, string key)
    {
        SceneDescription scene = field switch
        {
            "Spin" => new SceneDescription { Spin = 1 },
            "ViewDistance" => new SceneDescription { ViewDistance = 1.2 },
            "ViewInclination" => new SceneDescription { ViewInclination = 181 },
            "FieldOfView" => new SceneDescription { FieldOfView = 180 },
            _ => new SceneDescription { DiscInner = 25 },
        };
        Assert.Equal(key, GraviRayTrace.Rendering.Parameters.Validate(scene)?.Parameter.Key);
    }
}
