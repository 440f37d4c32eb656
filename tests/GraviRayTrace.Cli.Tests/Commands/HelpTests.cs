using System;
using System.CommandLine;
using System.Globalization;
using System.Linq;
using System.Text.RegularExpressions;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>The help of every command, in one language: -o for every file written, one placeholder style, no machine's values.</summary>
public sealed partial class HelpTests
{
    /// <summary>Every command of the tree, as the words that name it.</summary>
    public static TheoryData<string> Commands()
    {
        var all = new TheoryData<string>();
        void Walk(Command command, string path)
        {
            all.Add(path);
            foreach (Command sub in command.Subcommands)
            {
                Walk(sub, (path + " " + sub.Name).Trim());
            }
        }

        Walk(GravirayCli.BuildRoot(), string.Empty);
        return all;
    }

    /// <summary>A placeholder that is not upper case nor a list of choices ("&lt;spin&gt;", "&lt;output&gt;").</summary>
    [GeneratedRegex(@"<(?![A-Z0-9_=]+(\.[a-z0-9]+)?>)[^>\s|]+>")]
    private static partial Regex LowerCasePlaceholder();

    [Theory]
    [MemberData(nameof(Commands))]
    public void EveryCommandsHelpIsInOneLanguage(string command)
    {
        string[] args = [.. command.Split(' ', StringSplitOptions.RemoveEmptyEntries), "--help"];
        CliRun run = CliRunner.Run(args);
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Contains("Usage:", run.Output);
        Assert.DoesNotMatch(LowerCasePlaceholder(), run.Output);
        Assert.DoesNotContain(":" + Environment.ProcessId.ToString(CultureInfo.InvariantCulture), run.Output);
        string[] options = run.Output.Split('\n').SkipWhile(l => !l.StartsWith("Options:", StringComparison.Ordinal)).Skip(1)
            .TakeWhile(l => l.Length > 0 && l.StartsWith(' ')).ToArray();
        Assert.All(options.Where(l => l.TrimStart().StartsWith('-')), l => Assert.Matches(@"^\s+\S.*\S\s{2,}\S", l)); // every option has a description
    }

    [Theory]
    [InlineData("still")]
    [InlineData("video")]
    [InlineData("preview")]
    [InlineData("plot-rays")]
    [InlineData("path")]
    [InlineData("trace")]
    [InlineData("bench film")]
    [InlineData("bench accuracy")]
    [InlineData("texture sky")]
    [InlineData("texture disc")]
    [InlineData("demo")]
    [InlineData("scene schema")]
    public void EveryCommandThatWritesAFileTakesDashO(string command)
    {
        CliRun run = CliRunner.Run([.. command.Split(' '), "--help"]);
        Assert.Matches(@"-o, (--[a-z]+, )*--output <", run.Output);
    }

    [Fact]
    public void TheBenchsFrameCountIsNotCalledFrames()
    {
        // --frames is a list of frames everywhere else (render, control init, control reset).
        CliRun run = CliRunner.Run("bench", "film", "--help");
        Assert.DoesNotContain("--frames", run.Output);
        Assert.Contains("--count <N>", run.Output);
    }

    [Theory]
    [InlineData("still --spn 0.5", "unknown option '--spn' (did you mean --spin?)")]
    [InlineData("stil", "unknown command 'stil' (did you mean still?)")]
    [InlineData("control stauts x.control", "unknown command 'stauts' (did you mean status?)")]
    [InlineData("render x.control --exit-when-idel", "unknown option '--exit-when-idel' (did you mean --exit-when-idle?)")]
    public void AMisspeltNameIsAnsweredWithTheNearestOne(string command, string message)
    {
        CliRun run = CliRunner.Run(command.Split(' '));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains(message, run.Error);
    }

    [Fact]
    public void AMisspeltKeyOfAControlFileNamesTheKeyMeant()
    {
        string folder = System.IO.Directory.CreateTempSubdirectory("graviray-help-").FullName;
        try
        {
            string control = System.IO.Path.Combine(folder, "c.control");
            System.IO.File.WriteAllText(control, "DefaultPath\nframes\n8 6\n25\nLow\ndisc-outer=15\n0 1\n");
            CliRun run = CliRunner.Run("control", "status", control);
            Assert.Equal(2, run.ExitCode);
            Assert.Contains($"{control}:6: unknown setting 'disc-outer' (did you mean 'discOuter'?", run.Error);
        }
        finally
        {
            System.IO.Directory.Delete(folder, recursive: true);
        }
    }

    [Theory]
    [InlineData(6, "0:00:06")]
    [InlineData(3725, "1:02:05")]
    [InlineData(30 * 3600, "1 d 06:00:00")]
    public void TimesLeftAreWrittenOneWay(double seconds, string text) => Assert.Equal(text, LongTask.Eta(TimeSpan.FromSeconds(seconds)));
}
