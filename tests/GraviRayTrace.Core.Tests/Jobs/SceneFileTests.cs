using System;
using System.IO;
using System.Linq;
using System.Text;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Tests.Jobs;

public sealed class SceneFileTests : IDisposable
{
    private readonly string _folder = Path.Combine(Path.GetTempPath(), "graviray-scenefile-" + Guid.NewGuid().ToString("N"));

    public SceneFileTests() => Directory.CreateDirectory(_folder);

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void KeyframesAreHitExactlyAndTheControlFileFillsTheRest()
    {
        string json = """
            {
              // comments are allowed
              "description": "test",
              "keyframes": [
                { "time": 0, "distance": 40, "inclination": 80, "fov": 60 },
                { "time": 2, "distance": 20, "spin": 0.5 },
                { "time": 4, "distance": 30, "effects": "sky" },
              ]
            }
            """;
        SceneFile file = SceneFile.Parse(Encoding.UTF8.GetBytes(json), "orbit.json");
        var generator = new KeyframeSceneGenerator(file);
        var baseScene = new SceneDescription { CameraTilt = 7, Spin = 0.2 };
        Assert.Equal(101, generator.FrameCount(25));

        SceneDescription at0 = generator.Frame(baseScene, 0, 25), at2 = generator.Frame(baseScene, 50, 25), at4 = generator.Frame(baseScene, 100, 25);
        Assert.Equal(40, at0.ViewDistance);
        Assert.Equal(20, at2.ViewDistance);
        Assert.Equal(30, at4.ViewDistance);
        Assert.Equal(7, at2.CameraTilt);
        Assert.Equal(0.5, at0.Spin);
        Assert.Equal(Effects.Sky | Effects.Disc, at2.Effects);
        Assert.Equal(Effects.Sky, at4.Effects);

        // Monotone: between 40 and 20 the distance never dips below 20 (20 is a minimum of the keyframes).
        for (int frame = 0; frame <= 100; frame++)
        {
            Assert.InRange(generator.Frame(baseScene, frame, 25).ViewDistance, 20, 40);
        }

        Assert.Equal(new[] { "distance", "effects", "fov", "inclination", "spin" }, generator.PathKeys.Order(StringComparer.Ordinal).ToArray());
    }

    [Fact]
    public void AnglesTakeTheShortestWayUnlessAsGiven()
    {
        string Scene(string angles) => $$"""{ "angles": "{{angles}}", "keyframes": [ { "frame": 0, "viewAngle": 350 }, { "frame": 10, "viewAngle": 10 } ] }""";
        var shortest = new KeyframeSceneGenerator(SceneFile.Parse(Encoding.UTF8.GetBytes(Scene("shortest")), "a.json"));
        var asGiven = new KeyframeSceneGenerator(SceneFile.Parse(Encoding.UTF8.GetBytes(Scene("as-given")), "a.json"));
        Assert.Equal(360, shortest.Frame(new SceneDescription(), 5, 25).ViewAngle, 1e-12);
        Assert.Equal(370, shortest.Frame(new SceneDescription(), 10, 25).ViewAngle, 1e-12);
        Assert.Equal(180, asGiven.Frame(new SceneDescription(), 5, 25).ViewAngle, 1e-12);
    }

    [Theory]
    [InlineData("{ \"keyframes\": [ { \"time\": 0 },\n  { \"time\": 1, \"distnce\": 3 } ] }", ":2: $.keyframes[1].distnce: unknown key 'distnce'")]
    [InlineData("{ \"keyframes\": [ { \"time\": 0 } ],\n \"speed\": 2 }", ":2: $.speed: unknown key 'speed'")]
    [InlineData("{ \"keyframes\": [\n { \"time\": 0, \"spin\": 1.5 } ] }", ":2: $.keyframes[0].spin: spin")]
    [InlineData("{ \"keyframes\": [\n { \"time\": 0, \"spin\": \"fast\" } ] }", ":2: $.keyframes[0].spin: expected a number, not a string")]
    [InlineData("{ \"keyframes\": [\n { \"time\": 2 },\n { \"time\": 1 } ] }", ":3: $.keyframes[1].time: keyframes must go forward")]
    [InlineData("{ \"keyframes\": [\n { \"time\": 0 },\n { \"frame\": 1 } ] }", ":3: $.keyframes[1].frame: every keyframe of a file gives the same one")]
    [InlineData("{ \"keyframes\": [\n { \"distance\": 5 } ] }", ":2: $.keyframes[0]: has no time")]
    [InlineData("{ \"keyframes\": [ { \"time\": 0 }\n\n ", ":3: not valid JSON")]
    [InlineData("{ \"keyframes\": [] }", ":1: $.keyframes: expected an array of at least one keyframe")]
    [InlineData("{ \"keyframes\": [ { \"time\": 0, \"effects\": \"sky,glow\" } ] }", "unknown effect 'glow'")]
    [InlineData("{ \"keyframes\": [ { \"time\": 0, \"time\": 1 } ] }", "$.keyframes[0].time: given twice")]
    public void ErrorsNameTheFileTheLineAndTheJsonPath(string json, string expected)
    {
        var e = Assert.Throws<ControlFileException>(() => SceneFile.Parse(Encoding.UTF8.GetBytes(json), "/s/path.json"));
        Assert.StartsWith("/s/path.json:", e.Message, StringComparison.Ordinal);
        Assert.Contains(expected, e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AControlFileNamesASceneFileOnLineOneRelativeToItself()
    {
        Directory.CreateDirectory(Path.Combine(_folder, "scenes"));
        File.WriteAllText(Path.Combine(_folder, "scenes", "s.json"), """{ "keyframes": [ { "time": 0, "distance": 50 }, { "time": 1, "distance": 25 } ] }""");
        RenderJob job = Compile("Keyframes scenes/s.json\nout\n32 24\n10\nLow\nspin=0.3\ninclination=70\n0 1\n");
        Assert.Equal(11, job.Generator.FrameCount(job.Fps));
        (SceneDescription scene, _) = job.Frame(10);
        Assert.Equal(25, scene.ViewDistance);
        Assert.Equal(70, scene.ViewInclination);
        Assert.Equal(0.3, scene.Spin);

        // A key the keyframes set may not also be a setting: one of the two would be ignored.
        var twice = Assert.Throws<ControlFileException>(() => Compile("Keyframes scenes/s.json\nout\n32 24\n10\nLow\ndistance=30\n0 1\n"));
        Assert.Contains(":6: 'distance' is set for each frame by the camera path", twice.Message, StringComparison.Ordinal);

        var beyond = Assert.Throws<ControlFileException>(() => Compile("Keyframes scenes/s.json\nout\n32 24\n10\nLow\n0 1\n11 1\n").ValidateFrames([11]));
        Assert.Contains("frame 11 is beyond", beyond.Message, StringComparison.Ordinal);

        var missing = Assert.Throws<ControlFileException>(() => Compile("Keyframes scenes/none.json\nout\n32 24\n10\nLow\n0 1\n"));
        Assert.Contains("none.json", missing.Message, StringComparison.Ordinal);

        var outside = Assert.Throws<ControlFileException>(() => Compile("Keyframes ../s.json\nout\n32 24\n10\nLow\n0 1\n"));
        Assert.Contains(":1: the scene file must be inside the control file's folder", outside.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void TheFixedPathTakesTheCameraFromTheControlFile()
    {
        RenderJob job = Compile("Fixed\nout\n32 24\n10\nLow\ndistance=45\ninclination=60\nviewAngle=10\nviewAngleRate=2\nfov=40\n0 1\n");
        (SceneDescription scene, _) = job.Frame(50);
        Assert.Equal(45, scene.ViewDistance);
        Assert.Equal(60, scene.ViewInclination);
        Assert.Equal(20, scene.ViewAngle, 1e-12);
        Assert.Equal(40, scene.FieldOfView);

        var inside = Assert.Throws<ControlFileException>(() => Compile("Fixed\nout\n32 24\n10\nLow\ndistance=1\n0 1\n"));
        Assert.Contains(":6: distance:", inside.Message, StringComparison.Ordinal);

        var path = Assert.Throws<ControlFileException>(() => Compile("DefaultPath\nout\n32 24\n10\nLow\ndistance=45\n0 1\n"));
        Assert.Contains(":6: 'distance' is set for each frame by the camera path of DefaultPath", path.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void TheShippedSceneFilesRenderEveryFrame()
    {
        string folder = Path.Combine(Repository.Root, "controls", "scenes");
        string[] files = Directory.GetFiles(folder, "*.json");
        Assert.True(files.Length >= 3, "expected three example scene files in controls/scenes");
        foreach (string json in files)
        {
            var generator = new KeyframeSceneGenerator(SceneFile.Load(json));
            int count = generator.FrameCount(25);
            Assert.InRange(count, 2, 100_000);
            for (int frame = 0; frame < count; frame += 7)
            {
                SceneDescription scene = generator.Frame(new SceneDescription(), frame, 25);
                Assert.Null(Parameters.Validate(scene));
            }
        }
    }

    private RenderJob Compile(string text)
    {
        string path = Path.Combine(_folder, "c.control");
        return RenderJob.Compile(ControlFile.Parse(text, path), path);
    }
}
