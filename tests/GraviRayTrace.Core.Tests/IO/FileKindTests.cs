using System;
using System.Diagnostics;
using System.IO;
using System.Threading.Tasks;
using GraviRayTrace.IO;
using Xunit;

namespace GraviRayTrace.Tests.IO;

/// <summary>Paths that are not regular files: never opened (a FIFO would block), never replaced.</summary>
public sealed class FileKindTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-kind-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    /// <summary>A FIFO made with mkfifo(1) (.NET has no API for one).</summary>
    internal static string MakeFifo(string path)
    {
        using Process mkfifo = Process.Start("mkfifo", path);
        mkfifo.WaitForExit();
        Assert.Equal(0, mkfifo.ExitCode);
        return path;
    }

    [Fact]
    public void TheRuntimesStatShimIsReadInItsOwnLayout()
    {
        // FileKinds reads the runtime's private SystemNative_Stat through a copy of its FileStatus struct. If a runtime
        // changed that layout, device, inode, owner and size would be read from the wrong offsets: compared here with
        // stat(1)'s own, and the shim must be in use (its self-check at start passed), not silently left for .NET's APIs.
        Assert.False(OperatingSystem.IsWindows(), "the shim is the Unix path");
        Assert.True(FileKinds.UsesStat, "the stat shim failed its self-check: its FileStatus layout no longer matches this runtime's");
        string file = Path.Combine(_folder, "sized.bin");
        File.WriteAllBytes(file, new byte[12345]);
        var stat = new ProcessStartInfo("stat", ["-L", "-c", "%d %i %u %g %s", file]) { RedirectStandardOutput = true };
        using Process process = Process.Start(stat)!;
        string[] fields = process.StandardOutput.ReadToEnd().Trim().Split(' ');
        process.WaitForExit();
        Assert.Equal(0, process.ExitCode);
        Assert.Equal(new FileId(ulong.Parse(fields[0]), ulong.Parse(fields[1])), FileKinds.IdOf(file));
        Assert.Equal((uint.Parse(fields[2]), uint.Parse(fields[3])), FileKinds.Owner(file));
        Assert.Equal("12345", fields[4]);
    }

    [Fact]
    public void KindsAreToldApart()
    {
        Assert.False(OperatingSystem.IsWindows(), "these kinds are made with Unix tools");
        string file = Path.Combine(_folder, "f.txt");
        File.WriteAllText(file, "x");
        string link = Path.Combine(_folder, "link");
        File.CreateSymbolicLink(link, file);
        string dangling = Path.Combine(_folder, "dangling");
        File.CreateSymbolicLink(dangling, Path.Combine(_folder, "nothing"));
        string loopA = Path.Combine(_folder, "a"), loopB = Path.Combine(_folder, "b");
        File.CreateSymbolicLink(loopA, loopB);
        File.CreateSymbolicLink(loopB, loopA);
        string fifo = MakeFifo(Path.Combine(_folder, "fifo"));

        Assert.Equal(FileKind.Regular, FileKinds.Of(file, followLinks: true));
        Assert.Equal(FileKind.Regular, FileKinds.Of(link, followLinks: true));
        Assert.Equal(FileKind.SymbolicLink, FileKinds.Of(link, followLinks: false));
        Assert.Equal(FileKind.Directory, FileKinds.Of(_folder, followLinks: true));
        Assert.Equal(FileKind.Missing, FileKinds.Of(dangling, followLinks: true));
        Assert.Equal(FileKind.LinkLoop, FileKinds.Of(loopA, followLinks: true));
        Assert.Equal(FileKind.Special, FileKinds.Of(fifo, followLinks: true));
        Assert.Equal(FileKind.Special, FileKinds.Of("/dev/null", followLinks: true));
        Assert.Equal(FileKind.Missing, FileKinds.Of(Path.Combine(_folder, "none"), followLinks: true));

        Assert.Null(FileKinds.InputProblem(link));
        Assert.Contains("symbolic link to nothing", FileKinds.InputProblem(dangling));
        Assert.Contains("loop", FileKinds.InputProblem(loopA));
        Assert.Contains("FIFO", FileKinds.InputProblem(fifo));
    }

    [Fact]
    public async Task AFifoOrADeviceIsRefusedWithoutBlockingOrReadingForever()
    {
        string fifo = MakeFifo(Path.Combine(_folder, "fifo"));
        string zero = Path.Combine(_folder, "zero");
        File.CreateSymbolicLink(zero, "/dev/zero");

        // Opening the FIFO would block until a writer came; the read must be refused at once instead.
        Task<FileProblemException> read = Task.Run(() => Assert.Throws<FileProblemException>(() => FileKinds.ReadBounded(fifo, 1 << 20)));
        Assert.True(await Task.WhenAny(read, Task.Delay(TimeSpan.FromSeconds(30))) == read, "reading a FIFO blocked");
        Assert.Contains("FIFO", (await read).Message);
        Assert.Contains("FIFO, device", Assert.Throws<FileProblemException>(() => FileKinds.ReadBounded(zero, 1 << 20)).Message);
    }

    [Fact]
    public void ARegularFileLargerThanTheBoundIsRefused()
    {
        string file = Path.Combine(_folder, "big");
        File.WriteAllBytes(file, new byte[1000]);
        Assert.Equal(1000, FileKinds.ReadBounded(file, 1000).Length);
        Assert.Contains("larger than 999 bytes", Assert.Throws<FileProblemException>(() => FileKinds.ReadBounded(file, 999)).Message);
    }

    [Fact]
    public void OnlyRegularFilesAreReplaced()
    {
        string fifo = MakeFifo(Path.Combine(_folder, "out.fifo"));
        string target = Path.Combine(_folder, "target.png");
        File.WriteAllText(target, "keep");
        string link = Path.Combine(_folder, "out.link");
        File.CreateSymbolicLink(link, target);
        string folder = Directory.CreateDirectory(Path.Combine(_folder, "out.dir")).FullName;

        foreach (string path in new[] { fifo, link, folder, "/dev/null" })
        {
            FileProblemException e = Assert.Throws<FileProblemException>(() => AtomicFile.WriteAllText(path, "new"));
            Assert.Equal(path, e.Path);
        }

        Assert.Equal(FileKind.Special, FileKinds.Of(fifo, followLinks: false));
        Assert.Equal(FileKind.SymbolicLink, FileKinds.Of(link, followLinks: false));
        Assert.Equal("keep", File.ReadAllText(target));
        Assert.Equal(FileKind.Special, FileKinds.Of("/dev/null", followLinks: false));
        Assert.Empty(Directory.GetFiles(_folder, "*.tmp", new EnumerationOptions { AttributesToSkip = 0 }));

        AtomicFile.WriteAllText(target, "new");
        Assert.Equal("new", File.ReadAllText(target));
    }
}
