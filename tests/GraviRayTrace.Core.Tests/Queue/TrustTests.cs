using System;
using System.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

/// <summary>What a writer of a shared control file may make every worker do: by default, nothing outside its folder.</summary>
public sealed class TrustTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-trust-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Theory]
    [InlineData("../elsewhere", "", 2, "the output folder")]
    [InlineData("/tmp/anywhere", "", 2, "the output folder")]
    [InlineData("frames", "skyTexture=/etc/passwd\n", 6, "skyTexture")]
    [InlineData("frames", "discTexture=../../secret.png\n", 6, "discTexture")]
    public void PathsOutsideTheControlFilesFolderAreRefusedUnlessAllowed(string output, string settings, int line, string what)
    {
        string path = Path.Combine(_folder, "a.control");
        ControlFile file = ControlFile.Parse($"DefaultPath\n{output}\n16 12\n25\nLow\n{settings}0 1\n", path);
        ControlFileException e = Assert.Throws<ControlFileException>(() => RenderJob.Compile(file, path));
        Assert.StartsWith($"{path}:{line}: {what} must be inside the control file's folder", e.Message);
        Assert.NotNull(RenderJob.Compile(file, path, allowOutside: true));
    }

    [Fact]
    public void ASymlinkedOutputFolderIsRefused()
    {
        Directory.CreateDirectory(Path.Combine(_folder, "real"));
        Directory.CreateSymbolicLink(Path.Combine(_folder, "frames"), Path.Combine(_folder, "real"));
        string path = Path.Combine(_folder, "b.control");
        ControlFile file = ControlFile.Parse("DefaultPath\nframes\n16 12\n25\nLow\n0 1\n", path);
        Assert.Throws<ControlFileException>(() => RenderJob.Compile(file, path));
    }

    [Fact]
    public void ASymlinkedLockFileIsRefusedAndNothingIsCreatedThroughIt()
    {
        string path = Path.Combine(_folder, "c.control");
        File.WriteAllText(path, "DefaultPath\nframes\n16 12\n25\nLow\n0 1\n");
        string victim = Path.Combine(_folder, "victim");
        File.CreateSymbolicLink(path + ".lock", victim);
        var store = new ControlStore(path);
        ControlFileException e = Assert.Throws<ControlFileException>(() => store.Update(f => (f.With(0, new FrameEntry(FrameStatus.Finished)), 0)));
        Assert.Contains("symbolic link", e.Message);
        Assert.False(File.Exists(victim));
        Assert.Contains("0 1", File.ReadAllText(path));
    }
}
