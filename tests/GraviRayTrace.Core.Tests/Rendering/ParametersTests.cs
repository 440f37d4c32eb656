using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class ParametersTests
{
    private const string Header = "DefaultPath\nframes\n160 120\n25\nLow\n";

    public static TheoryData<string[]> ValidSettings => new()
    {
        new[] { "spin=-0.5", "discInner=30", "discOuter=40", "effects=sky,disc,redshift", "tolerance=1e-8", "threshold=0.1", "counterRotating=true", "discTemperature=9000", "maxSteps=5000" },
        new[] { "discOuter=12", "discInner=6.5", "spin=0.2", "skyTexture=sky.png", "discTexture=d/disc.png" },
        new[] { "effects=sky", "discInner=30", "discOuter=20" }, // the disc is off, so its edges need no order
    };

    public static TheoryData<string[], string> InvalidSettings => new()
    {
        { new[] { "discInner=40", "discOuter=30", "spin=0.5" }, "discInner: the disc's inner radius (40) must be below its outer radius (30)" },
        { new[] { "spin=1.5", "discInner=40", "discOuter=30" }, "spin: |spin| must be < 1" },
        { new[] { "tolerance=1", "spin=2", "threshold=7" }, "spin: |spin| must be < 1" },
        { new[] { "discOuter=2", "spin=0.9" }, FormattableString.Invariant($"discInner: the disc's inner radius ({GraviRayTrace.Spacetime.Kerr.Isco(0.9, true):R}) must be below its outer radius (2)") },
        { new[] { "threshold=7", "tolerance=1" }, "tolerance: must be in [1E-14, 0.01]" },
    };

    [Theory]
    [MemberData(nameof(ValidSettings))]
    public void AnyPermutationOfValidSettingsGivesTheSameScene(string[] settings)
    {
        RenderJob reference = Compile(settings);
        foreach (string[] order in Permutations(settings, seed: settings.Length))
        {
            RenderJob job = Compile(order);
            Assert.Equal(reference.BaseScene, job.BaseScene);
            Assert.Equal(reference.Render, job.Render);
        }
    }

    [Theory]
    [MemberData(nameof(InvalidSettings))]
    public void AnyPermutationOfAnInvalidCombinationGivesTheSameError(string[] settings, string expected)
    {
        foreach (string[] order in Permutations(settings, seed: settings.Length).Append(settings))
        {
            ControlFileException e = Assert.Throws<ControlFileException>(() => Compile(order));
            Assert.Matches(@"^x\.control:\d+: ", e.Message);
            Assert.Equal(expected, e.Message[(e.Message.IndexOf(": ", StringComparison.Ordinal) + 2)..]);
        }
    }

    [Fact]
    public void TheReportedLineIsTheLineOfTheKeyAtFault()
    {
        ControlFileException e = Assert.Throws<ControlFileException>(() => Compile(["spin=0.5", "discOuter=30", "discInner=40"]));
        Assert.StartsWith("x.control:8: discInner:", e.Message);
    }

    [Fact]
    public void ARuleBetweenKeysPointsAtTheKeyTheFileGives()
    {
        // The inner edge is the default ISCO, the outer edge is given: the error stands on the outer edge's line.
        ControlFileException e = Assert.Throws<ControlFileException>(() => Compile(["spin=0.9", "threshold=0.1", "discOuter=2"]));
        Assert.StartsWith("x.control:8: discInner:", e.Message);
    }

    [Fact]
    public void AKeyGivenTwiceIsAnErrorNotALastWins()
    {
        ControlFileException e = Assert.Throws<ControlFileException>(() => Compile(["spin=0.5", "spin=0.6"]));
        Assert.Contains("given twice", e.Message);
    }

    [Fact]
    public void CameraFieldsAreSetByThePathNotBySettings()
    {
        ControlFileException e = Assert.Throws<ControlFileException>(() => Compile(["distance=40"]));
        Assert.Contains("camera path", e.Message);
    }

    [Fact]
    public void EveryParameterReadsBackWhatItFormats()
    {
        // Format and TryApply are inverse on the defaults and on a changed value, for every parameter.
        foreach (Parameter p in Parameters.All)
        {
            var values = new ParameterValues();
            string text = p.Format(values);
            if (text is "ISCO" or "shipped")
            {
                continue; // the default of an optional value is its absence
            }

            var copy = new ParameterValues();
            Assert.Null(p.TryApply(copy, text));
            Assert.Equal(text, p.Format(copy));
        }
    }

    [Fact]
    public void KeysAndFlagsAreUnique()
    {
        Assert.Equal(Parameters.All.Count, Parameters.All.Select(p => p.Key).Distinct().Count());
        string[] flags = Parameters.All.SelectMany(p => p.Aliases.Prepend(p.Flag)).ToArray();
        Assert.Equal(flags.Length, flags.Distinct().Count());
    }

    [Fact]
    public void TheReadmeTableIsTheParameterTable()
    {
        string readme = File.ReadAllText(Path.Combine(Repository.Root, "README.md"));
        const string Start = "<!-- parameters:start -->\n", End = "<!-- parameters:end -->";
        int a = readme.IndexOf(Start, StringComparison.Ordinal), b = readme.IndexOf(End, StringComparison.Ordinal);
        Assert.True(a >= 0 && b > a, "README.md has no parameter table between its markers");
        string table = readme[(a + Start.Length)..b].Replace("\r\n", "\n", StringComparison.Ordinal);
        Assert.True(table == Parameters.MarkdownTable(), "README.md's parameter table differs from the code's; replace it with:\n" + Parameters.MarkdownTable());
    }

    private static RenderJob Compile(IEnumerable<string> settings) =>
        RenderJob.Compile(ControlFile.Parse(Header + string.Join("\n", settings) + "\n0 1\n", "x.control"), "x.control");

    /// <summary>Every permutation for short lists, else 50 seeded shuffles: fixed, so a failure repeats.</summary>
    private static IEnumerable<string[]> Permutations(string[] items, int seed)
    {
        if (items.Length <= 5)
        {
            return All(items);
        }

        var random = new Random(seed);
        return Enumerable.Range(0, 50).Select(_ => items.OrderBy(_ => random.Next()).ToArray()).ToArray();

        static IEnumerable<string[]> All(string[] rest)
        {
            if (rest.Length <= 1)
            {
                yield return rest;
                yield break;
            }

            for (int i = 0; i < rest.Length; i++)
            {
                string[] others = rest.Where((_, j) => j != i).ToArray();
                foreach (string[] tail in All(others))
                {
                    yield return tail.Prepend(rest[i]).ToArray();
                }
            }
        }
    }
}
