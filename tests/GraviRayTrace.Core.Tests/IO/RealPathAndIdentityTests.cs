using System;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using GraviRayTrace.IO;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;
using Xunit;

namespace GraviRayTrace.Tests.IO;

/// <summary>Real paths through links in any component, file identity, and the PNG check's two ends.</summary>
public sealed class RealPathAndIdentityTests : IDisposable
{
    private readonly string _folder = RealPath.Of(Directory.CreateTempSubdirectory("graviray-real-").FullName);

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string At(string relative) => Path.Combine(_folder, relative);

    private static string Run(string tool, params string[] args)
    {
        var start = new ProcessStartInfo(tool) { RedirectStandardOutput = true, UseShellExecute = false };
        foreach (string arg in args)
        {
            start.ArgumentList.Add(arg);
        }

        using Process process = Process.Start(start)!;
        string output = process.StandardOutput.ReadToEnd();
        process.WaitForExit();
        Assert.Equal(0, process.ExitCode);
        return output.Trim();
    }

    [Fact]
    public void EveryComponentsLinkIsResolvedAsRealpathDoes()
    {
        Assert.False(OperatingSystem.IsWindows(), "the links are Unix symbolic links; realpath(1) is the reference");
        Directory.CreateDirectory(At("outside/deep"));
        Directory.CreateDirectory(At("film"));
        Directory.CreateSymbolicLink(At("film/scenes"), "../outside"); // relative, in the middle of the path
        Directory.CreateSymbolicLink(At("film/abs"), At("outside/deep")); // absolute
        File.WriteAllText(At("outside/deep/x.json"), "{}");

        foreach (string path in new[] { "film/scenes/deep/x.json", "film/abs/x.json", "film/abs/../deep/x.json", "film/scenes/frames/not-yet.png", "film/./scenes//deep" })
        {
            // realpath -m: the same resolution, missing components allowed. GNU's, no code of ours.
            Assert.Equal(Run("realpath", "-m", At(path)), RealPath.Of(At(path)));
        }

        Assert.False(RealPath.IsInside(At("film"), At("film/scenes/frames")));
        Assert.True(RealPath.IsInside(At("film"), At("film/frames/f.png")));
        Assert.True(RealPath.IsInside(At("film"), At("film")));
        Assert.False(RealPath.IsInside(At("film"), At("film-other/f.png")));
    }

    [Fact]
    public void LinksThatLoopAreAProblemNotAHang()
    {
        Assert.False(OperatingSystem.IsWindows(), "the links are Unix symbolic links");
        File.CreateSymbolicLink(At("a"), At("b"));
        File.CreateSymbolicLink(At("b"), At("a"));
        FileProblemException e = Assert.Throws<FileProblemException>(() => RealPath.Of(At("a/x")));
        Assert.Contains("loop", e.Message);
    }

    [Fact]
    public void OneFileHasOneIdentityWhateverItsNames()
    {
        Assert.False(OperatingSystem.IsWindows(), "ln(1) makes the hard link");
        File.WriteAllText(At("f"), "x");
        File.WriteAllText(At("g"), "x");
        Run("ln", At("f"), At("hard"));
        File.CreateSymbolicLink(At("soft"), At("f"));

        Assert.NotNull(FileKinds.IdOf(At("f")));
        Assert.Equal(FileKinds.IdOf(At("f")), FileKinds.IdOf(At("hard")));
        Assert.Equal(FileKinds.IdOf(At("f")), FileKinds.IdOf(At("soft")));
        Assert.Equal(FileKinds.IdOf(At("f")), FileKinds.IdOf(Path.Combine(_folder, ".", "..", Path.GetFileName(_folder), "f")));
        Assert.NotEqual(FileKinds.IdOf(At("f")), FileKinds.IdOf(At("g")));
        Assert.Null(FileKinds.IdOf(At("none")));
    }

    /// <summary>
    /// The FileStatus struct copied from the runtime's native shim (libSystem.Native) must still match it: a runtime
    /// that changed its layout would give wrong kinds and identities without a compile error. Every field read is
    /// checked against what public APIs and stat(1) say of the same file.
    /// </summary>
    [Fact]
    public void TheNativeStatLayoutStillMatchesTheRuntimes()
    {
        if (OperatingSystem.IsWindows())
        {
            throw new PlatformNotSupportedException("the shim's stat is Unix only");
        }

        string file = At("sized");
        File.WriteAllBytes(file, new byte[12345]);
        File.SetUnixFileMode(file, UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.GroupRead | UnixFileMode.OtherExecute);
        File.SetLastWriteTimeUtc(file, new DateTime(2021, 3, 4, 5, 6, 7, DateTimeKind.Utc));
        (long size, long mtime, int mode, long inode) = FileKinds.StatForLayoutCheck(file) ?? throw new InvalidOperationException("no shim");
        Assert.Equal(12345, size);
        Assert.Equal(new DateTimeOffset(2021, 3, 4, 5, 6, 7, TimeSpan.Zero).ToUnixTimeSeconds(), mtime);
        Assert.Equal((int)File.GetUnixFileMode(file), mode & 0xFFF);
        Assert.Equal(0x8000, mode & 0xF000);
        Assert.Equal(long.Parse(Run("stat", "-c", "%i", file), CultureInfo.InvariantCulture), inode);
        Assert.Equal(Run("stat", "-c", "%d", file), FileKinds.IdOf(file)!.Value.Volume.ToString(CultureInfo.InvariantCulture));
    }

    private string Png(string name, int width, int height)
    {
        using var image = new Image<Rgb24>(width, height, new Rgb24(10, 20, 30));
        image.SaveAsPng(At(name));
        return At(name);
    }

    [Fact]
    public void APngPassesOnlyWholeAndOfItsSize()
    {
        string good = Png("good.png", 33, 25);
        byte[] bytes = File.ReadAllBytes(good);
        Assert.Null(PngCheck.Problem(good, 33, 25));
        Assert.Equal("is 33 x 25, not the film's 34 x 25", PngCheck.Problem(good, 34, 25));

        File.WriteAllBytes(At("cut.png"), bytes[..^1]);
        Assert.StartsWith("is a truncated PNG", PngCheck.Problem(At("cut.png"), 33, 25));
        File.WriteAllBytes(At("head.png"), bytes[..20]);
        Assert.StartsWith("is a damaged PNG", PngCheck.Problem(At("head.png"), 33, 25));
        File.WriteAllBytes(At("empty.png"), []);
        Assert.Equal("is empty", PngCheck.Problem(At("empty.png"), 33, 25));
        File.WriteAllText(At("text.png"), "root:x:0:0:root:/root:/bin/sh\n");
        Assert.StartsWith("is not a PNG", PngCheck.Problem(At("text.png"), 33, 25));
        Assert.Equal("not found", PngCheck.Problem(At("none.png"), 33, 25));
        Assert.Equal("is a folder, not a PNG", PngCheck.Problem(_folder, 33, 25));
        if (!OperatingSystem.IsWindows())
        {
            File.CreateSymbolicLink(At("link.png"), good);
            Assert.StartsWith("is a symbolic link", PngCheck.Problem(At("link.png"), 33, 25));
        }
    }
}
