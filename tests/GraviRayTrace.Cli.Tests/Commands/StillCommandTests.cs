using System;
using System.IO;
using System.Linq;
using GraviRayTrace.Cli.Commands;
using GraviRayTrace.Scenes;
using SixLabors.ImageSharp;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

public sealed class StillCommandTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-still-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void TheOptionsBuildTheDefaultScene()
    {
        var command = new StillCommand();
        SceneDescription scene = command.ValuesFrom(command.Parse(string.Empty)).Scene;
        Assert.Equal(new SceneDescription() with { SkyTexture = null, DiscTexture = null }, scene);
    }

    [Fact]
    public void EveryFieldIsAnOption()
    {
        var command = new StillCommand();
        SceneDescription scene = command.ValuesFrom(command.Parse(
            "--view-distance 50 --view-inclination 70 --view-angle 30 --camera-tilt 5 --camera-aperture 2 --camera-yaw 0.1 --fov 0 " +
            "--spin -0.5 --disc-inner 7 --disc-outer 15 --counter-rotating --effects sky,disc,redshift,beaming --disc-temperature 8000 --tolerance 1e-8")).Scene;
        Assert.Equal(50, scene.ViewDistance);
        Assert.Equal(70, scene.ViewInclination);
        Assert.Equal(30, scene.ViewAngle);
        Assert.Equal(5, scene.CameraTilt);
        Assert.Equal(2, scene.CameraAperture);
        Assert.Equal(0.1, scene.CameraYaw);
        Assert.Null(scene.FieldOfView);
        Assert.Equal(-0.5, scene.Spin);
        Assert.Equal(7, scene.DiscInner);
        Assert.Equal(15, scene.DiscOuter);
        Assert.True(scene.CounterRotatingDisc);
        Assert.Equal(Effects.Sky | Effects.Disc | Effects.Redshift | Effects.Beaming, scene.Effects);
        Assert.Equal(8000, scene.DiscTemperature);
        Assert.Equal(1e-8, scene.Tolerance);
    }

    [Fact]
    public void ASceneFrameComesFromThePath()
    {
        var command = new StillCommand();
        SceneDescription scene = command.ValuesFrom(command.Parse("--scene DefaultPath --frame 250 --fps 25")).Scene;
        Assert.Equal(600 - (2.53 * 10), scene.ViewDistance, 1e-12);
        Assert.Equal(30, scene.ViewAngle, 1e-12);
    }

    [Fact]
    public void TheDefaultStillRendersWithNoSceneOptions()
    {
        string output = Path.Combine(_folder, "still.png");
        CliRun run = CliRunner.Run("still", "--output", output, "--width", "64", "--height", "48", "--quality", "Low");
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Contains("64x48 Low", run.Output);
        using Image image = Image.Load(output);
        Assert.Equal(64, image.Width);
        Assert.Empty(Directory.GetFiles(_folder, "*.tmp"));
    }

    [Theory]
    [InlineData("--spin", "1.5", "--spin")]
    [InlineData("--view-distance", "1", "--view-distance")]
    [InlineData("--effects", "sky,glow", "glow")]
    [InlineData("--width", "0", "--width")]
    [InlineData("--frame", "3", "--scene")]
    public void BadOptionsExitWithTwoAndWriteNothing(string option, string value, string named)
    {
        string output = Path.Combine(_folder, "still.png");
        CliRun run = CliRunner.Run("still", "--output", output, option, value);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(named, run.Error);
        Assert.Empty(Directory.GetFiles(_folder));
    }

    [Fact]
    public void AnUndeterminedPixelIsPrintedWithTheTraceCommandThatReproducesIt()
    {
        string output = Path.Combine(_folder, "bad.png");
        CliRun run = CliRunner.Run("still", "--output", output, "--width", "4", "--height", "3", "--quality", "Low", "--max-steps", "3");
        Assert.True(run.ExitCode == 0, run.Error);
        string line = run.Output.Split('\n').First(l => l.Contains("re-trace it with: ", StringComparison.Ordinal));
        string command = line[(line.IndexOf("re-trace it with: ", StringComparison.Ordinal) + "re-trace it with: ".Length)..].Trim();
        Assert.StartsWith("graviray trace --spin 0.9 --distance 30 --inclination 80 --alpha ", command);

        // The printed command, with the same step budget, is the same ray: undetermined the same way.
        string[] args = [.. command.Split(' ').Skip(1), "--max-steps", "3"];
        CliRun trace = CliRunner.Run(args);
        Assert.True(trace.ExitCode == 0, trace.Error);
        Assert.Contains("\"outcome\":\"undetermined\"", trace.Output);
    }

    [Fact]
    public void AMissingTextureExitsWithTwoAndWritesNothing()
    {
        string output = Path.Combine(_folder, "still.png");
        CliRun run = CliRunner.Run("still", "--output", output, "--sky-texture", Path.Combine(_folder, "no-sky.png"));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("no-sky.png", run.Error);
        Assert.False(File.Exists(output));
    }

    [Fact]
    public void AMissingOutputFolderExitsWithTwo()
    {
        CliRun run = CliRunner.Run("still", "--output", Path.Combine(_folder, "none", "still.png"));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("folder does not exist", run.Error);
    }

    [Fact]
    public void AFrameBeyondThePathIsRejected()
    {
        CliRun run = CliRunner.Run("still", "--scene", "DefaultPath", "--frame", "999999", "--output", Path.Combine(_folder, "x.png"));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("frames 0 to", run.Error);
    }
}
