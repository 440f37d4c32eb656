using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Text.RegularExpressions;
using Xunit;

namespace GraviRayTrace.Tests.Architecture;

/// <summary>The README's layout as a rule: each folder of Core names only the folders it may depend on.</summary>
public partial class LayeringTests
{
    private static readonly Dictionary<string, string[]> s_allowed = new()
    {
        ["IO"] = [],
        ["Numerics"] = [],
        ["Spacetime"] = ["Numerics"],
        ["Tracing"] = ["Numerics", "Spacetime"],
        ["Scenes"] = ["Numerics", "Spacetime", "Tracing"],
        ["Rendering"] = ["IO", "Numerics", "Spacetime", "Tracing", "Scenes"],
        ["Queue"] = ["IO"],
        ["Jobs"] = ["IO", "Numerics", "Spacetime", "Tracing", "Scenes", "Rendering", "Queue"],
    };

    [Fact]
    public void EveryCoreFolderUsesOnlyTheLayersBelowIt()
    {
        string core = Path.Combine(Repository.Root, "src", "GraviRayTrace.Core");
        string[] folders = Directory.GetDirectories(core).Select(Path.GetFileName).Where(f => f is not ("bin" or "obj")).ToArray()!;
        Assert.Equal(s_allowed.Keys.Order(), folders.Order());
        var violations = new List<string>();
        foreach (string folder in folders)
        {
            foreach (string file in Directory.GetFiles(Path.Combine(core, folder), "*.cs", SearchOption.AllDirectories))
            {
                foreach (Match m in Reference().Matches(File.ReadAllText(file)))
                {
                    string used = m.Groups[1].Value;
                    if (used != folder && !s_allowed[folder].Contains(used))
                    {
                        violations.Add($"{folder}/{Path.GetFileName(file)} uses {used}");
                    }
                }
            }
        }

        Assert.True(violations.Count == 0, string.Join("\n", violations.Distinct()));
    }

    [Fact]
    public void TheLibraryReadsNoEnvironmentAndWritesNoConsole()
    {
        string core = Path.Combine(Repository.Root, "src", "GraviRayTrace.Core");
        string[] offenders = Directory.GetFiles(core, "*.cs", SearchOption.AllDirectories)
            .Where(f => !f.Contains($"{Path.DirectorySeparatorChar}obj{Path.DirectorySeparatorChar}", StringComparison.Ordinal))
            .Where(f => File.ReadAllText(f) is string text && (text.Contains("GetEnvironmentVariable", StringComparison.Ordinal) || text.Contains("Console.", StringComparison.Ordinal)))
            .Select(Path.GetFileName)
            .ToArray()!;
        Assert.Empty(offenders);
    }

    [Fact]
    public void TheHostsHelpersAndReportsUseNoCommand()
    {
        // The Cli's layers: its commands use the helpers (Cli) and the reports (Cli.Reports), never the other way; only
        // the command tree itself (GravirayCli, with Program) names the commands.
        string cli = Path.Combine(Repository.Root, "src", "GraviRayTrace.Cli");
        string[] files = Directory.GetFiles(cli, "*.cs").Concat(Directory.GetFiles(Path.Combine(cli, "Reports"), "*.cs")).ToArray();
        Assert.Contains(files, f => Path.GetFileName(f) == "Charts.cs");
        string[] offenders = files
            .Where(f => Path.GetFileName(f) is not ("GravirayCli.cs" or "Program.cs"))
            .Where(f => CommandReference().IsMatch(File.ReadAllText(f)))
            .Select(Path.GetFileName)
            .ToArray()!;
        Assert.Empty(offenders);
    }

    [GeneratedRegex(@"\bCommands\.|\b\w+Command\.\w")]
    private static partial Regex CommandReference();

    [GeneratedRegex(@"\bGraviRayTrace\.(IO|Numerics|Spacetime|Tracing|Scenes|Rendering|Queue|Jobs)\b")]
    private static partial Regex Reference();
}
