using System;
using System.IO;
using System.Linq;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

public sealed class ControlFileTests : IDisposable
{
    private const string File2015 = "\uFEFFGraviRayTraceSharp.Scene.DefaultPathSceneGenerator, GraviRayTraceSharp\r\nC:\\\\render\\\\out\r\n1600 1200\r\n25\r\nHigh\r\n0 3\r\n1 2\r\n2 1\r\n";

    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-control-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void The2015FormatReadsAsItIs()
    {
        ControlFile file = ControlFile.Parse(File2015, "film.control");
        Assert.Equal("GraviRayTraceSharp.Scene.DefaultPathSceneGenerator, GraviRayTraceSharp", file.Header[0].Text);
        RenderJob job = RenderJob.Compile(file, "film.control");
        Assert.IsType<DefaultPathSceneGenerator>(job.Generator);
        Assert.Equal((1600, 1200, 25.0, QualityMode.High), (job.Render.Width, job.Render.Height, job.Fps, job.Render.Quality));
        Assert.Equal(FrameStatus.Finished, file.Frames[0].Status);
        Assert.Equal(new FrameEntry(FrameStatus.Processing), file.Frames[1]);
        Assert.Equal(FrameStatus.Pending, file.Frames[2].Status);
        Assert.False(file.Frames[1].IsStale(DateTimeOffset.MaxValue)); // a 2015 claim has no lease
    }

    [Fact]
    public void ExtensionsRoundTrip()
    {
        string text = "DefaultPath\nframes\n160 120\n25\nLow\nspin=-0.5\neffects=sky,disc,redshift\n0 2 host-a:17 2026-12-13T06:00:00.000Z\n1 1\n";
        ControlFile file = ControlFile.Parse(text, "c");
        Assert.Equal(text, file.Format());
        FrameEntry claim = file.Frames[0];
        Assert.Equal("host-a:17", claim.Holder);
        Assert.Equal(new DateTimeOffset(2026, 12, 13, 6, 0, 0, TimeSpan.Zero), claim.LeaseExpiry);
        Assert.True(claim.IsStale(claim.LeaseExpiry!.Value));
        Assert.False(claim.IsStale(claim.LeaseExpiry!.Value.AddSeconds(-1)));
        SceneDescription scene = RenderJob.Compile(file, "c").BaseScene;
        Assert.Equal(-0.5, scene.Spin);
        Assert.Equal(Effects.Sky | Effects.Disc | Effects.Redshift, scene.Effects);
    }

    [Theory]
    [InlineData("DefaultPath\nframes\n160\n25\nLow\n0 1\n", 3, "width height")]
    [InlineData("DefaultPath\nframes\n160 120\nfast\nLow\n0 1\n", 4, "frames per second")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nBest\n0 1\n", 5, "quality")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nLow\n0 1\n1 4\n", 7, "frame line")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nLow\n0 1\n0 3\n", 7, "twice")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nLow\nspin=2\n0 1\n", 6, "spin")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nLow\ncolour=red\n0 1\n", 6, "unknown setting")]
    [InlineData("DefaultPath\nframes\n160 120\n25\nLow\n0 2 host yesterday\n", 6, "lease expiry")]
    [InlineData("DefaultPath\nframes\n", 3, "5 header lines")] // the first missing line
    public void MalformedFilesNameTheLineAndWhatWasExpected(string text, int line, string expected)
    {
        ControlFileException e = Assert.Throws<ControlFileException>(() => RenderJob.Compile(ControlFile.Parse(text, "x.control"), "x.control"));
        Assert.StartsWith($"x.control:{line}:", e.Message);
        Assert.Contains(expected, e.Message);
    }

    [Fact]
    public void ARewriteChangesOnlyTheFrameLinesThatChanged()
    {
        // Comments, blank lines, CRLF, the byte-order mark and untouched lines (spacing included) stay as they were.
        string text = "\uFEFF# film\r\nDefaultPath\r\nframes\r\n160 120\r\n25\r\nLow\r\n\r\n# settings\r\nspin=0.5\r\n0  1\r\n1 1\r\n# tail\r\n";
        ControlFile file = ControlFile.Parse(text, "c");
        string changed = file.With(1, new FrameEntry(FrameStatus.Finished)).Format();
        Assert.Equal(text.Replace("1 1\r\n", "1 3\r\n", StringComparison.Ordinal), changed);
        Assert.Equal(text, file.Format());

        // A new frame goes after the last frame line, with the file's line end.
        string added = file.WithFrames([new(7, FrameEntry.Pending)]).Format();
        Assert.Equal(text.Replace("1 1\r\n", "1 1\r\n7 1\r\n", StringComparison.Ordinal), added);
    }

    [Fact]
    public void AnUpdateKeepsTheFilesPermissions()
    {
        if (OperatingSystem.IsWindows())
        {
            return;
        }

        string path = Path.Combine(_folder, "m.control");
        File.WriteAllText(path, "DefaultPath\nframes\n160 120\n25\nLow\n0 1\n");
        const UnixFileMode Shared = UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.GroupRead | UnixFileMode.GroupWrite | UnixFileMode.OtherRead;
        File.SetUnixFileMode(path, Shared);
        new ControlStore(path).Update(f => (f.With(0, new FrameEntry(FrameStatus.Finished)), 0));
        Assert.Equal(Shared, File.GetUnixFileMode(path));
        Assert.Contains("0 3", File.ReadAllText(path));
    }

    [Fact]
    public void AnOversizedControlFileIsRefusedNotReadIntoMemory()
    {
        string path = Path.Combine(_folder, "huge.control");
        using (var stream = new FileStream(path, FileMode.CreateNew))
        {
            stream.SetLength(ControlStore.MaxBytes + 1L); // a sparse file: as /dev/zero would read, without the memory
        }

        ControlFileException e = Assert.Throws<ControlFileException>(() => new ControlStore(path).Read());
        Assert.Contains("larger than", e.Message);
    }

    [Fact]
    public void ARewriteThroughTheStoreKeepsTheByteOrderMark()
    {
        string path = Path.Combine(_folder, "bom.control");
        File.WriteAllText(path, "\uFEFFDefaultPath\nframes\n160 120\n25\nLow\n0 1\n", new System.Text.UTF8Encoding(false));
        new ControlStore(path).Update(f => (f.With(0, new FrameEntry(FrameStatus.Finished)), 0));
        byte[] bytes = File.ReadAllBytes(path);
        Assert.Equal(new byte[] { 0xEF, 0xBB, 0xBF, (byte)'D' }, bytes[..4]);
        Assert.EndsWith("0 3\n", File.ReadAllText(path));
    }

    [Fact]
    public void FrameListsExpandRangesAndSteps()
    {
        Assert.True(FrameList.TryParse("1-9:4,150,3", out var frames, out _));
        Assert.Equal(new[] { 1, 3, 5, 9, 150 }, frames.ToArray());
        Assert.False(FrameList.TryParse("9-1", out _, out string? error));
        Assert.Contains("9-1", error);
        Assert.False(FrameList.TryParse("1-5:0", out _, out _));
        Assert.False(FrameList.TryParse("", out _, out _));
    }

    [Fact]
    public void AnUpdateReplacesTheFileWhole()
    {
        string path = Path.Combine(_folder, "a.control");
        File.WriteAllText(path, "DefaultPath\nframes\n160 120\n25\nLow\n0 1\n1 1\n");
        var store = new ControlStore(path);
        bool done = store.Update(f => (f.With(1, new FrameEntry(FrameStatus.Finished)), true));
        Assert.True(done);
        Assert.Equal("DefaultPath\nframes\n160 120\n25\nLow\n0 1\n1 3\n", File.ReadAllText(path));
        Assert.Equal(new[] { "a.control", "a.control.lock" }, Directory.GetFiles(_folder).Select(Path.GetFileName).Order().ToArray());

        // A change that returns null writes nothing.
        DateTime before = File.GetLastWriteTimeUtc(path);
        store.Update(f => ((ControlFile?)null, 0));
        Assert.Equal(before, File.GetLastWriteTimeUtc(path));
    }

    [Fact]
    public void ALockThatIsNeverReleasedIsAClearErrorAndChangesNothing()
    {
        string path = Path.Combine(_folder, "b.control");
        string text = "DefaultPath\nframes\n160 120\n25\nLow\n0 1\n";
        File.WriteAllText(path, text);
        using var held = new FileStream(path + ".lock", FileMode.OpenOrCreate, FileAccess.ReadWrite, FileShare.None);
        var store = new ControlStore(path) { LockTimeout = TimeSpan.FromMilliseconds(300) };
        ControlLockTimeoutException e = Assert.Throws<ControlLockTimeoutException>(() => store.Update(f => (f.With(0, new FrameEntry(FrameStatus.Finished)), 0)));
        Assert.Contains("could not lock", e.Message);
        Assert.Equal(text, File.ReadAllText(path));
    }
}
