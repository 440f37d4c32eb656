using System.IO;
using System.Linq;
using System.Text.RegularExpressions;
using Xunit;

namespace GraviRayTrace.Tests.Docs;

/// <summary>The README and docs/ as a user reads them: short, about the program, and with no link that leads nowhere.</summary>
public sealed partial class ReadmeTests
{
    private static string[] Documents() =>
        [Path.Combine(Repository.Root, "README.md"), .. Directory.GetFiles(Path.Combine(Repository.Root, "docs"), "*.md")];

    [Fact]
    public void TheReadmeIsAtMost400Lines()
    {
        int lines = File.ReadAllLines(Path.Combine(Repository.Root, "README.md")).Length;
        Assert.True(lines <= 400, $"README.md has {lines} lines; move detail to docs/");
    }

    /// <summary>Words about how the project was made, not about the program: history belongs in git.</summary>
    [GeneratedRegex(@"\b([Tt]his|[Tt]he|[Tt]hat|[Aa]|[Oo]ne|[Nn]ext|[Ll]ast|[Ll]atest|[Ee]arlier) stop\b|\bstop's\b|\b[Ss]ession\b|(?<![\w/|])I(?![\w/|])|\bI'm\b|\bI've\b")]
    private static partial Regex MakingWords();

    [Fact]
    public void TheDocumentsSpeakOfTheProgramNotOfHowItWasMade()
    {
        foreach (string document in Documents())
        {
            string[] lines = File.ReadAllLines(document);
            string[] hits = lines.Select((line, i) => (line, i))
                .Where(l => MakingWords().Matches(l.line).Any(m => m.Value != "I" || !l.line.Contains("I/O", System.StringComparison.Ordinal)))
                .Select(l => $"{Path.GetFileName(document)}:{l.i + 1}: {l.line.Trim()}")
                .ToArray();
            Assert.True(hits.Length == 0, string.Join("\n", hits));
        }
    }

    [GeneratedRegex(@"\]\(([^)#\s]+)(#[^)]*)?\)")]
    private static partial Regex Link();

    [Fact]
    public void EveryRelativeLinkLeadsToAFile()
    {
        foreach (string document in Documents())
        {
            foreach (Match link in Link().Matches(File.ReadAllText(document)))
            {
                string target = link.Groups[1].Value;
                if (target.Contains("://", System.StringComparison.Ordinal))
                {
                    continue;
                }

                string path = Path.Combine(Path.GetDirectoryName(document)!, target);
                Assert.True(File.Exists(path) || Directory.Exists(path), $"{Path.GetFileName(document)} links to {target}, which is not there");
            }
        }
    }
}
