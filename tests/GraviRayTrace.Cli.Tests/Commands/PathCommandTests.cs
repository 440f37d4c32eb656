using System;
using System.IO;
using SixLabors.ImageSharp;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

public sealed class PathCommandTests : IDisposable
{
    private readonly string _folder = Path.Combine(Path.GetTempPath(), "graviray-path-" + Guid.NewGuid().ToString("N"));

    public PathCommandTests()
    {
        Directory.CreateDirectory(Path.Combine(_folder, "scenes"));
        File.WriteAllText(Path.Combine(_folder, "scenes", "orbit.json"), """
            { "keyframes": [ { "time": 0, "distance": 40, "inclination": 80, "viewAngle": 0, "fov": 60 }, { "time": 2, "viewAngle": 90 } ] }
            """);
    }

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void ASceneFileIsChartedAndSampledAtLowQuality()
    {
        string scene = Path.Combine(_folder, "scenes", "orbit.json");
        CliRun run = CliRunner.Run("path", scene, "--thumbs", "3", "--thumb-width", "32", "--fps", "10");
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Contains("the path of frames 0 to 20 (2.0 s at 10 fps)", run.Output, StringComparison.Ordinal);
        Assert.Contains("Low-quality frames 0, 10, 20", run.Output, StringComparison.Ordinal);
        var chart = Image.Identify(Path.Combine(_folder, "scenes", "orbit-path.png"));
        Assert.Equal((1200, 1260), (chart.Width, chart.Height));

        // Three 32 x 24 thumbnails (the default 4:3 frame) in a row, 4-pixel gaps.
        var sheet = Image.Identify(Path.Combine(_folder, "scenes", "orbit-path-sheet.png"));
        Assert.Equal(((3 * 36) + 4, 24 + 8), (sheet.Width, sheet.Height));
    }

    [Fact]
    public void AControlFileNamingTheSceneFileIsChartedOverItsFrames()
    {
        string control = Path.Combine(_folder, "orbit.control");
        CliRun init = CliRunner.Run("control", "init", control, "--generator", "Keyframes scenes/orbit.json", "--fps", "5", "--width", "40", "--height", "20", "--quality", "Low", "--set", "spin=0.5");
        Assert.True(init.ExitCode == 0, init.Error);
        Assert.Contains("11 frames of Keyframes orbit.json at 5 fps", init.Output, StringComparison.Ordinal);
        CliRun run = CliRunner.Run("path", control, "--thumbs", "2", "--thumb-width", "20", "--columns", "1");
        Assert.True(run.ExitCode == 0, run.Error);
        var sheet = Image.Identify(Path.Combine(_folder, "orbit-path-sheet.png"));
        Assert.Equal((20 + 8, (2 * 14) + 4), (sheet.Width, sheet.Height));

        // The frames of the file render and are named from it.
        CliRun render = CliRunner.Run("render", control, "--frames", "10");
        Assert.True(render.ExitCode == 0, render.Error);
        Assert.True(File.Exists(Path.Combine(_folder, "frames", "frame00010.png")));
    }

    [Fact]
    public void AFixedCameraNeedsNoFileAndFramesCanBeNamedAsIn2015()
    {
        string control = Path.Combine(_folder, "still-life.control");
        File.WriteAllText(control, "Fixed\nout\n24 16\n25\nLow\ndistance=25\ninclination=75\nfov=50\nviewAngleRate=10\nframeNames=render\n0 1\n25 1\n");
        CliRun render = CliRunner.Run("render", control);
        Assert.True(render.ExitCode == 0, render.Error);
        Assert.True(File.Exists(Path.Combine(_folder, "out", "render_00000.png")));
        Assert.True(File.Exists(Path.Combine(_folder, "out", "render_00025.png")));
        Assert.False(File.Exists(Path.Combine(_folder, "out", "frame00000.png")));

        // A still of a frame is the worker's frame, to the byte, and the camera turned 10 degrees in the second.
        string still = Path.Combine(_folder, "still.png");
        CliRun one = CliRunner.Run("still", "--control", control, "--frame", "25", "-o", still);
        Assert.True(one.ExitCode == 0, one.Error);
        Assert.Equal(File.ReadAllBytes(Path.Combine(_folder, "out", "render_00025.png")), File.ReadAllBytes(still));
        Assert.NotEqual(File.ReadAllBytes(Path.Combine(_folder, "out", "render_00000.png")), File.ReadAllBytes(still));

        CliRun video = CliRunner.Run("preview", control, "--thumbs", "2", "--thumb-width", "16", "--gif-width", "16");
        Assert.True(video.ExitCode == 0, video.Error);
    }

    [Fact]
    public void ABadSceneFileIsExitCodeTwoNamingTheLine()
    {
        string scene = Path.Combine(_folder, "scenes", "bad.json");
        File.WriteAllText(scene, "{ \"keyframes\": [\n  { \"time\": 0, \"inclinaton\": 80 } ] }");
        CliRun run = CliRunner.Run("path", scene);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("bad.json:2: $.keyframes[0].inclinaton: unknown key", run.Error, StringComparison.Ordinal);
        Assert.False(File.Exists(Path.Combine(_folder, "scenes", "bad-path.png")));
    }
}
