using System;
using System.CommandLine;
using System.IO;
using System.Linq;
using System.Text.Json;
using GraviRayTrace.Cli.Commands;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

public sealed class TraceCommandTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-cli-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void EveryOptionOfEveryCommandHasHelpText()
    {
        RootCommand root = GravirayCli.BuildRoot();
        Assert.NotEmpty(root.Subcommands);
        int options = 0;
        void Check(Command command, string path)
        {
            Assert.False(string.IsNullOrWhiteSpace(command.Description), path);
            foreach (Option option in command.Options.Where(o => o.Name is not "--help" and not "-h" and not "-?"))
            {
                Assert.False(string.IsNullOrWhiteSpace(option.Description), $"{path} {option.Name}");
                options++;
            }

            foreach (Argument argument in command.Arguments)
            {
                Assert.False(string.IsNullOrWhiteSpace(argument.Description), $"{path} {argument.Name}");
            }

            foreach (Command sub in command.Subcommands)
            {
                Check(sub, path + " " + sub.Name);
            }
        }

        foreach (Command command in root.Subcommands)
        {
            Check(command, command.Name);
        }

        Assert.True(options > 60, $"{options} options checked");
    }

    [Fact]
    public void OptionsParseWithoutRunning()
    {
        var command = new TraceCommand();
        ParseResult parse = command.Parse("--spin -0.5 --distance 25 --inclination 17 --alpha 3.5 --beta -2 --disc-outer 20 --tolerance 1e-10");
        Assert.Empty(parse.Errors);
        Assert.Equal(-0.5, parse.GetValue(command.SpinOption));
        Assert.Equal(25, parse.GetValue(command.DistanceOption));
        Assert.Equal(17, parse.GetValue(command.InclinationOption));
        Assert.Equal(3.5, parse.GetValue(command.AlphaOption));
        Assert.Equal(-2, parse.GetValue(command.BetaOption));
        Assert.Equal(20, parse.GetValue(command.DiscOuterOption));
        Assert.Null(parse.GetValue(command.DiscInnerOption));
        Assert.Equal(1e-10, parse.GetValue(command.ToleranceOption));
    }

    [Fact]
    public void DefaultsAreTheDocumentedScene()
    {
        var command = new TraceCommand();
        ParseResult parse = command.Parse("--alpha 1 --beta 1");
        Assert.Equal(0.9, parse.GetValue(command.SpinOption));
        Assert.Equal(1000, parse.GetValue(command.DistanceOption));
        Assert.Equal(80, parse.GetValue(command.InclinationOption));
        Assert.Equal(1e-9, parse.GetValue(command.ToleranceOption));
        Assert.Equal(0, parse.GetValue(command.ThreadsOption)); // 0: all cores, the rule of every command
    }

    [Fact]
    public void OneRayPrintsOneJsonObject()
    {
        CliRun run = CliRunner.Run("trace", "--spin", "0", "--alpha", "8", "--beta", "3", "--inclination", "80");
        Assert.Equal(0, run.ExitCode);
        using JsonDocument json = JsonDocument.Parse(run.Output);
        Assert.Equal("escaped", json.RootElement.GetProperty("outcome").GetString());
        Assert.Equal(1, json.RootElement.GetProperty("crossings").GetInt32());
        Assert.True(json.RootElement.GetProperty("steps").GetInt32() > 10);
        Assert.True(json.RootElement.GetProperty("rhsEvaluations").GetInt32() > 60);
        Assert.True(json.RootElement.GetProperty("drift").GetDouble() > 0);
    }

    [Theory]
    [InlineData("--spin", "1", "--spin")]
    [InlineData("--inclination", "200", "--inclination")]
    [InlineData("--distance", "1.2", "--distance")]
    [InlineData("--disc-inner", "30", "--disc-inner")]
    [InlineData("--tolerance", "0.5", "--tolerance")]
    public void BadValuesExitWithTwoAndNameTheOption(string option, string value, string named)
    {
        string[] args = option == "--disc-inner"
            ? ["trace", "--alpha", "1", "--beta", "1", option, value, "--disc-outer", "20"]
            : ["trace", "--alpha", "1", "--beta", "1", option, value];
        CliRun run = CliRunner.Run(args);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(named, run.Error);
    }

    [Fact]
    public void ARayNeedsBothCoordinates()
    {
        CliRun run = CliRunner.Run("trace", "--alpha", "1");
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("--beta", run.Error);
        Assert.Equal(2, CliRunner.Run("trace").ExitCode);
        Assert.Equal(2, CliRunner.Run("trace", "--alpha", "1", "--beta", "1", "--sample").ExitCode);
    }

    [Fact]
    public void UnknownOptionsAndNonNumbersExitWithTwo()
    {
        Assert.Equal(2, CliRunner.Run("trace", "--alfa", "1").ExitCode);
        CliRun run = CliRunner.Run("trace", "--alpha", "one", "--beta", "1");
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("one", run.Error);
    }

    [Fact]
    public void ABatchKeepsGoingPastBadLinesAndNamesFileAndLine()
    {
        string input = Path.Combine(_folder, "rays.jsonl");
        File.WriteAllLines(input,
        [
            "{\"id\":\"a\",\"spin\":0.9,\"distance\":1000,\"inclination\":80,\"alpha\":2,\"beta\":5.5,\"discOuter\":20}",
            "{\"id\":\"b\",\"spin\":1.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}",
            "not json",
            "{\"id\":\"c\",\"spin\":0,\"distance\":1000,\"inclination\":80,\"alpha\":3,\"beta\":2}",
        ]);
        CliRun run = CliRunner.Run("trace", "--input", input);
        Assert.Equal(0, run.ExitCode);
        string[] lines = run.Output.Split('\n', StringSplitOptions.RemoveEmptyEntries);
        Assert.Equal(4, lines.Length);
        Assert.Contains("\"id\":\"a\",\"outcome\":\"disc\"", lines[0]);
        Assert.Contains("\"id\":\"b\",\"outcome\":\"error\",\"message\":\"|spin| must be \\u003C 1\"", lines[1]);
        Assert.Contains("\"outcome\":\"error\"", lines[2]);
        Assert.Contains("\"id\":\"c\",\"outcome\":\"horizon\"", lines[3]);
        Assert.Contains(input + ":2: spin: |spin| must be < 1", run.Error);
        Assert.Contains(input + ":3: line:", run.Error);
    }

    [Fact]
    public void AMissingInputFileExitsWithTwo()
    {
        CliRun run = CliRunner.Run("trace", "--input", Path.Combine(_folder, "none.jsonl"));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("none.jsonl", run.Error);
    }

    [Fact]
    public void PathWritesTheRaysPointsAsCsv()
    {
        string path = Path.Combine(_folder, "ray.csv");
        CliRun run = CliRunner.Run("trace", "--alpha", "5", "--beta", "1", "--disc-outer", "20", "--path", path);
        Assert.Equal(0, run.ExitCode);
        string[] lines = File.ReadAllLines(path);
        Assert.Equal("mino,r,theta,phi,x,y,z", lines[0]);
        Assert.True(lines.Length > 20);
        double[] first = lines[1].Split(',').Select(double.Parse).ToArray();
        Assert.Equal(1000, first[1]);
        Assert.Empty(Directory.GetFiles(_folder, "*.tmp"));
    }

    [Fact]
    public void ABadRayWritesNoPathFile()
    {
        string path = Path.Combine(_folder, "ray.csv");
        CliRun run = CliRunner.Run("trace", "--alpha", "5", "--beta", "1", "--spin", "2", "--path", path);
        Assert.Equal(2, run.ExitCode);
        Assert.False(File.Exists(path));
        Assert.Empty(Directory.GetFiles(_folder));
    }

    [Fact]
    public void TheSampleBatchRuns()
    {
        CliRun run = CliRunner.Run("trace", "--sample");
        Assert.Equal(0, run.ExitCode);
        string[] lines = run.Output.Split('\n', StringSplitOptions.RemoveEmptyEntries);
        Assert.Equal(19, lines.Length);
        Assert.Single(lines, l => l.Contains("\"outcome\":\"error\""));
        Assert.Contains(lines, l => l.Contains("\"outcome\":\"disc\""));
        Assert.Contains(lines, l => l.Contains("\"outcome\":\"escaped\""));
        Assert.Contains(lines, l => l.Contains("\"outcome\":\"horizon\""));
    }

    [Fact]
    public void HelpListsTheOptions()
    {
        CliRun run = CliRunner.Run("trace", "--help");
        Assert.Equal(0, run.ExitCode);
        foreach (string option in new[] { "--spin", "--distance", "--inclination", "--alpha", "--beta", "--disc-inner", "--disc-outer", "--tolerance", "--max-steps", "--input", "--sample", "--path", "--threads" })
        {
            Assert.Contains(option, run.Output);
        }
    }
}
