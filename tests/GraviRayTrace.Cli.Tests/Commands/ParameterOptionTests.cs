using System;
using System.IO;
using GraviRayTrace.Cli.Commands;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>The parameter table as the commands show it: one name per thing, order-free settings, errors naming what was typed.</summary>
public sealed class ParameterOptionTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-params-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Theory]
    [InlineData("--set", "discInner=30", "--set", "discOuter=40")]
    [InlineData("--set", "discOuter=40", "--set", "discInner=30")]
    public void ControlInitSettingsDoNotDependOnTheirOrder(params string[] sets)
    {
        string control = Path.Combine(_folder, "a.control");
        CliRun run = CliRunner.Run(["control", "init", control, "--frames", "0-3", .. sets]);
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Contains("discInner=30", File.ReadAllText(control));
    }

    [Theory]
    [InlineData("--set", "discInner=40", "--set", "discOuter=30")]
    [InlineData("--set", "discOuter=30", "--set", "discInner=40")]
    public void AnInvalidCombinationIsTheSameErrorInEitherOrderAndWritesNothing(params string[] sets)
    {
        string control = Path.Combine(_folder, "b.control");
        CliRun run = CliRunner.Run(["control", "init", control, "--frames", "0-3", .. sets]);
        Assert.Equal(2, run.ExitCode);
        Assert.Equal("error: --set discInner: the disc's inner radius (40) must be below its outer radius (30)", run.Error.Trim());
        Assert.False(File.Exists(control));
    }

    [Theory]
    [InlineData("--distance")]
    [InlineData("--view-distance")]
    public void OneThingHasOneNameAndTheOldOneIsAnAlias(string flag)
    {
        var command = new StillCommand();
        SceneDescription scene = command.ValuesFrom(command.Parse(flag + " 50")).Scene;
        Assert.Equal(50, scene.ViewDistance);
    }

    [Theory]
    [InlineData("--distance", "1")]
    [InlineData("--view-distance", "1")]
    [InlineData("--view-inclination", "200")]
    [InlineData("--inclination", "-1")]
    [InlineData("--spin", "NaN")]
    [InlineData("--tolerance", "fine")]
    public void AnErrorNamesTheFlagAsTyped(string flag, string value)
    {
        CliRun run = CliRunner.Run("still", "--output", Path.Combine(_folder, "x.png"), flag, value);
        Assert.Equal(2, run.ExitCode);
        Assert.StartsWith("error: " + flag + ": ", run.Error);
    }

    [Fact]
    public void ThreadsZeroMeansAllCoresOnEveryCommand()
    {
        CliRun trace = CliRunner.Run("trace", "--alpha", "3", "--beta", "2", "--threads", "0");
        Assert.True(trace.ExitCode == 0, trace.Error);
        CliRun still = CliRunner.Run("still", "--output", Path.Combine(_folder, "t.png"), "--width", "8", "--height", "6", "--quality", "Low", "--threads", "0");
        Assert.True(still.ExitCode == 0, still.Error);
        CliRun negative = CliRunner.Run("trace", "--alpha", "3", "--beta", "2", "--threads", "-1");
        Assert.Equal(2, negative.ExitCode);
        Assert.Contains("--threads", negative.Error);
    }
}
