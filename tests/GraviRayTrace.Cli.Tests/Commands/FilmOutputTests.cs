using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.IO;
using System.Linq;
using GraviRayTrace.Cli.Tests.Queue;
using GraviRayTrace.Tests;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>
/// Outputs never replace a film's own files, and a video or preview is made of exactly the film's frames: each case
/// here was an exit 0 with a wrong or missing output, a crash (exit 134) or a hang before.
/// </summary>
[Collection("worker processes")]
public sealed class FilmOutputTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-film-").FullName;

    public void Dispose()
    {
        foreach (string link in Directory.EnumerateFileSystemEntries(_folder, "*", SearchOption.AllDirectories).Where(p => new FileInfo(p).LinkTarget is not null).ToList())
        {
            File.Delete(link); // links first, so the delete does not follow one out of the folder
        }

        Directory.Delete(_folder, recursive: true);
    }

    private string Control => Path.Combine(_folder, "c.control");

    private string Frame(int n) => Path.Combine(_folder, "frames", $"frame{n:D5}.png");

    /// <summary>Five 33 x 25 frames numbered 0, 57, ... 228, all finished.</summary>
    private void RenderFilm(string generator = "DefaultPath", string frames = "0-228:57")
    {
        CliRun init = CliRunner.Run("control", "init", Control, "--generator", generator, "--width", "33", "--height", "25", "--quality", "Low", "--fps", "10", "--frames", frames);
        Assert.True(init.ExitCode == 0, init.Error);
        CliRun render = CliRunner.Run("render", Control);
        Assert.True(render.ExitCode == 0, render.Error);
    }

    /// <summary>Every file below the folder with its bytes: what a refused command must leave as it was.</summary>
    private Dictionary<string, byte[]> Snapshot() =>
        Directory.EnumerateFiles(_folder, "*", new EnumerationOptions { RecurseSubdirectories = true, AttributesToSkip = 0 })
            .Where(f => new FileInfo(f).LinkTarget is null)
            .ToDictionary(f => f, File.ReadAllBytes);

    private void AssertUnchanged(Dictionary<string, byte[]> before)
    {
        Dictionary<string, byte[]> after = Snapshot();
        Assert.Equal(before.Keys.Order(), after.Keys.Order());
        foreach ((string file, byte[] bytes) in before)
        {
            Assert.True(bytes.AsSpan().SequenceEqual(after[file]), $"{file} changed");
        }
    }

    [Theory]
    [InlineData("video c.control -o c.control", "--output", "is the control file")]
    [InlineData("video c.control -o ./sub/../c.control", "--output", "is the control file")]
    [InlineData("video c.control -o C.CONTROL", "--output", "is the control file")]
    [InlineData("video c.control -o c.control.lock", "--output", "is the control file's lock")]
    [InlineData("video c.control -o frames/frame00057.png", "--output", "is frame 57 of the film")]
    [InlineData("video c.control -o scenes/orbit.json", "--output", "is the film's scene file")]
    [InlineData("preview c.control -o c.control", "--output", "is the control file")]
    [InlineData("preview c.control --sheet frames/frame00000.png", "--sheet", "is frame 0 of the film")]
    [InlineData("still --control c.control --frame 57 -o c.control", "--output", "is the control file")]
    [InlineData("still --control c.control --frame 57 -o scenes/orbit.json", "--output", "is the film's scene file")]
    [InlineData("path c.control --no-sheet -o frames/frame00114.png", "--output", "is frame 114 of the film")]
    [InlineData("bench film --control c.control --count 1 --output c.control", "--output", "is the control file")]
    [InlineData("plot-rays --output c.control", "--output", "is a control file")]
    [InlineData("plot-rays --output c.control.lock", "--output", "is the lock of the control file")]
    public void AnOutputOverTheFilmsOwnFilesIsRefusedAndChangesNothing(string command, string option, string what)
    {
        Directory.CreateDirectory(Path.Combine(_folder, "scenes"));
        Directory.CreateDirectory(Path.Combine(_folder, "sub"));
        File.Copy(Path.Combine(Repository.Root, "controls", "scenes", "orbit.json"), Path.Combine(_folder, "scenes", "orbit.json"));
        RenderFilm("Keyframes scenes/orbit.json", "0-4");
        Dictionary<string, byte[]> before = Snapshot();
        string[] args = command.Split(' ').Select(a => a.Contains('/', StringComparison.Ordinal) || a.Contains(".control", StringComparison.Ordinal) || a.Contains(".CONTROL", StringComparison.Ordinal) ? Path.Combine(_folder, a) : a).ToArray();
        if (command.Contains("frame00057", StringComparison.Ordinal) || command.Contains("frame00114", StringComparison.Ordinal))
        {
            // The scene-file film lists frames 0-4; these commands name frames of a film that lists 57 and 114.
            File.Delete(Control);
            File.Delete(Control + ".lock");
            foreach (string png in Directory.GetFiles(Path.Combine(_folder, "frames")))
            {
                File.Delete(png);
            }

            RenderFilm();
            before = Snapshot();
        }

        CliRun run = CliRunner.Run(args);
        Assert.True(run.ExitCode == 2, $"exit {run.ExitCode}: {run.Output} {run.Error}");
        Assert.Contains($"error: {option}: ", run.Error);
        Assert.Contains(what, run.Error);
        AssertUnchanged(before);
    }

    [Theory]
    [InlineData("frames")]
    [InlineData("./frames")]
    [InlineData("FRAMES/../frames")]
    public void ASecondFilmNamingTheSameOutputFolderIsRefused(string folder)
    {
        RenderFilm();
        Dictionary<string, byte[]> before = Snapshot();
        string other = Path.Combine(_folder, "b.control");
        File.WriteAllText(other, $"DefaultPath\n{folder}\n33 25\n10\nLow\n0 1\n57 1\n");
        CliRun run = CliRunner.Run("render", other);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("holds the frames of another film, ../c.control", run.Error);
        Assert.Contains("give " + other + " an output folder of its own", run.Error);
        Dictionary<string, byte[]> after = Snapshot();
        foreach ((string file, byte[] bytes) in before)
        {
            Assert.True(bytes.AsSpan().SequenceEqual(after[file]), $"{file} changed"); // the first film's frames and file
        }

        Assert.All(after.Keys.Except(before.Keys), f => Assert.StartsWith(other, f, StringComparison.Ordinal)); // only b.control and its lock are new
    }

    [Fact]
    public void AHardLinkToTheControlFileIsTheControlFile()
    {
        Assert.False(OperatingSystem.IsWindows(), "ln(1) makes the hard link");
        RenderFilm();
        string link = Path.Combine(_folder, "other-name.mp4");
        using (Process ln = Process.Start("ln", [Control, link]))
        {
            ln.WaitForExit();
            Assert.Equal(0, ln.ExitCode);
        }

        Dictionary<string, byte[]> before = Snapshot();
        CliRun run = CliRunner.Run("video", Control, "-o", link);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains($"{link} is the control file ({Control})", run.Error);
        AssertUnchanged(before);
    }

    /// <summary>A PNG's two ends claiming 16000 x 16000: what the header check reads, without 768 MB of pixels.</summary>
    private static byte[] HugePngHeader()
    {
        using var image = new Image<Rgb24>(1, 1);
        using var buffer = new MemoryStream();
        image.SaveAsPng(buffer);
        byte[] png = buffer.ToArray();
        System.Buffers.Binary.BinaryPrimitives.WriteUInt32BigEndian(png.AsSpan(16), 16000);
        System.Buffers.Binary.BinaryPrimitives.WriteUInt32BigEndian(png.AsSpan(20), 16000);
        return png;
    }

    private static void Break(string png, string how)
    {
        byte[] good = File.ReadAllBytes(png);
        File.Delete(png);
        switch (how)
        {
            case "empty":
                File.WriteAllBytes(png, []);
                break;
            case "one byte":
                File.WriteAllBytes(png, [0x89]);
                break;
            case "truncated":
                File.WriteAllBytes(png, good[..(good.Length / 2)]);
                break;
            case "jpeg":
                using (Image<Rgb24> image = Image.Load<Rgb24>(good))
                {
                    image.SaveAsJpeg(png);
                }

                break;
            case "link":
                File.CreateSymbolicLink(png, "/etc/passwd");
                break;
            case "huge":
                File.WriteAllBytes(png, HugePngHeader());
                break;
            default:
                throw new ArgumentException(how);
        }
    }

    [Theory]
    [InlineData("empty", "is empty")]
    [InlineData("one byte", "is not a PNG")]
    [InlineData("truncated", "is a truncated PNG")]
    [InlineData("jpeg", "is not a PNG")]
    [InlineData("link", "is a symbolic link")]
    [InlineData("huge", "is 16000 x 16000, not the film's 33 x 25")]
    public void ABrokenFrameIsAnErrorNamingItNeverASilentDrop(string how, string problem)
    {
        RenderFilm();
        Break(Frame(114), how);
        string video = Path.Combine(_folder, "film.mp4");
        File.WriteAllText(video, "the old film");
        CliRun run = CliRunner.Run("video", Control, "-o", video);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains($"frame 114: {Frame(114)} {problem}", run.Error);
        Assert.Contains("control reset --broken", run.Error);
        Assert.Equal("the old film", File.ReadAllText(video));

        // preview leaves it out and says so, without a crash.
        CliRun preview = CliRunner.Run("preview", Control, "--gif", Path.Combine(_folder, "p.gif"), "--sheet", Path.Combine(_folder, "s.png"));
        Assert.True(preview.ExitCode == 0, preview.Error);
        Assert.Contains($"left out 1 broken frame: frame 114: {Frame(114)} {problem}", preview.Output);
        using Image gif = Image.Load(Path.Combine(_folder, "p.gif"));
        Assert.Equal(4, gif.Frames.Count);

        // status does not count it finished, and reset --broken returns it alone to pending.
        CliRun status = CliRunner.Run("control", "status", Control);
        Assert.Contains("4 finished", status.Output);
        Assert.Contains($"frame 114: {Frame(114)} {problem}", status.Output);
        CliRun reset = CliRunner.Run("control", "reset", Control, "--broken");
        Assert.True(reset.ExitCode == 0, reset.Error);
        Assert.Contains("1 frame returned to pending", reset.Output);
        Assert.Matches(@"\n114 1\r?\n", File.ReadAllText(Control));
        Assert.Matches(@"\n171 3 ", File.ReadAllText(Control));
    }

    [Fact]
    public void StatusReportsBrokenFramesInJson()
    {
        RenderFilm();
        Break(Frame(0), "one byte");
        CliRun status = CliRunner.Run("control", "status", Control, "--json");
        Assert.True(status.ExitCode == 0, status.Error);
        using var json = System.Text.Json.JsonDocument.Parse(status.Output);
        Assert.Equal(4, json.RootElement.GetProperty("finished").GetInt32());
        Assert.Equal(1, json.RootElement.GetProperty("broken").GetInt32());
        Assert.Equal(0, json.RootElement.GetProperty("brokenFrames")[0].GetProperty("frame").GetInt32());
    }

    [FfmpegFact]
    public void WithGapsAllowedABrokenFrameIsLeftOutAndSaid()
    {
        RenderFilm();
        Break(Frame(114), "truncated");
        string video = Path.Combine(_folder, "film.mp4");
        CliRun run = CliRunner.Run("video", Control, "-o", video, "--allow-gaps");
        Assert.True(run.ExitCode == 0, run.Error);
        Assert.Contains("4 frames at 10 fps", run.Output);
        Assert.Contains($"left out 1 broken frame: frame 114: {Frame(114)} is a truncated PNG", run.Output);
        Assert.Contains("nb_read_frames=4\n", VideoCommandTests.Probe(video));
        Assert.Equal(4, Mp4Check.VideoFrames(video));
    }

    /// <summary>A stand-in for ffmpeg: a shell script that reads its input, then does what a test needs.</summary>
    private string FakeFfmpeg(string body)
    {
        if (OperatingSystem.IsWindows())
        {
            throw new PlatformNotSupportedException("the stand-in is a shell script");
        }

        string script = Path.Combine(_folder, "fake-ffmpeg");
        File.WriteAllText(script, "#!/bin/sh\nfor out; do :; done\n" + body + "\n");
        File.SetUnixFileMode(script, UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.UserExecute);
        return script;
    }

    private string[] TempFiles() => Directory.GetFiles(_folder, "*.tmp", new EnumerationOptions { RecurseSubdirectories = true, AttributesToSkip = 0 });

    [Fact]
    public void AVideoCutShortIsNeverRenamedOverTheOldOne()
    {
        // As ffmpeg on a full disk: it exits 0 after a failed write, leaving an MP4 whose media box is cut short.
        RenderFilm();
        string ffmpeg = FakeFfmpeg("cat > /dev/null\nprintf '\\000\\000\\000\\030ftypisom\\000\\000\\002\\000isomiso2\\000\\000\\020\\000mdat' > \"$out\"\nexit 0");
        string video = Path.Combine(_folder, "film.mp4");
        File.WriteAllText(video, "the old film");
        CliRun run = CliRunner.Run("video", Control, "-o", video, "--ffmpeg", ffmpeg);
        Assert.Equal(1, run.ExitCode);
        Assert.Contains("not a whole MP4", run.Error);
        Assert.Contains("cut short", run.Error);
        Assert.Equal("the old film", File.ReadAllText(video));
        Assert.Empty(TempFiles());
    }

    [Fact]
    public void ANonFfmpegIsNamedForWhatItIs()
    {
        RenderFilm();
        CliRun truth = CliRunner.Run("video", Control, "--ffmpeg", "/bin/true");
        Assert.Equal(2, truth.ExitCode);
        Assert.Contains("--ffmpeg: /bin/true exited 0 but wrote no video (is it ffmpeg?)", truth.Error);
        Assert.DoesNotContain(".tmp", truth.Error);

        string text = Path.Combine(_folder, "not-a-program");
        File.WriteAllText(text, "root:x:0:0");
        CliRun passwd = CliRunner.Run("video", Control, "--ffmpeg", text);
        Assert.Equal(2, passwd.ExitCode);
        Assert.Contains($"--ffmpeg: {text} cannot be run", passwd.Error);
        Assert.DoesNotContain("not found", passwd.Error);
        Assert.False(File.Exists(Path.ChangeExtension(Control, ".mp4")));
    }

    [Fact]
    public void AMissingFramesFolderIsSaidNotNoFrameIsFinished()
    {
        RenderFilm();
        Directory.Delete(Path.Combine(_folder, "frames"), recursive: true);
        CliRun run = CliRunner.Run("video", Control);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("5 frames are marked finished, but the output folder", run.Error);
        Assert.Contains("does not exist", run.Error);
    }

    [Fact]
    public void AFrameThatCannotBeReadEndsTheRunWithoutAHangOrATempFile()
    {
        // The second frame read fails as on a flaky share (EIO); ffmpeg's stand-in would wait for its input for ever.
        RenderFilm();
        string ffmpeg = FakeFfmpeg("cat > /dev/null\nsleep 2\necho late > \"$out\"");
        var watch = Stopwatch.StartNew();
        (int code, string output) = Worker.Run(new Dictionary<string, string> { ["GRAVIRAY_FAULT"] = "read-error:2" }, "video", Control, "--ffmpeg", ffmpeg);
        Assert.True(code == 1, output);
        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(60), "it hung");
        Assert.Contains("frame 57:", output);
        Assert.Contains("could not be read (Input/output error", output);
        System.Threading.Thread.Sleep(2500); // the stand-in would have written its file by now, had it not been stopped
        Assert.Empty(TempFiles());
        Assert.False(File.Exists(Path.ChangeExtension(Control, ".mp4")));
    }

    [Fact]
    public void ALinkedParentFolderDoesNotLetOutputsOrInputsOut()
    {
        Assert.False(OperatingSystem.IsWindows(), "the links are Unix symbolic links");
        string outside = Directory.CreateTempSubdirectory("graviray-outside-").FullName;
        try
        {
            string film = Path.Combine(_folder, "film");
            Directory.CreateDirectory(film);
            Directory.CreateSymbolicLink(Path.Combine(film, "scenes"), outside);
            File.Copy(Path.Combine(Repository.Root, "controls", "scenes", "orbit.json"), Path.Combine(outside, "o.json"));
            string control = Path.Combine(film, "c.control");

            File.WriteAllText(control, "DefaultPath\nscenes/frames\n8 6\n25\nLow\n0 1\n");
            CliRun render = CliRunner.Run("render", control);
            Assert.Equal(2, render.ExitCode);
            Assert.Contains($"{control}:2: the output folder must be inside the control file's folder", render.Error);

            File.WriteAllText(control, "Keyframes scenes/o.json\nframes\n8 6\n25\nLow\n0 1\n");
            CliRun keyframes = CliRunner.Run("render", control);
            Assert.Equal(2, keyframes.ExitCode);
            Assert.Contains($"{control}:1: the scene file must be inside the control file's folder", keyframes.Error);

            File.Copy(Path.Combine(Repository.Root, "textures", "sky.png"), Path.Combine(outside, "sky.png"));
            File.WriteAllText(control, "DefaultPath\nframes\n8 6\n25\nLow\nskyTexture=scenes/sky.png\n0 1\n");
            CliRun texture = CliRunner.Run("render", control);
            Assert.Equal(2, texture.ExitCode);
            Assert.Contains($"{control}:6: skyTexture must be inside the control file's folder", texture.Error);

            Assert.Equal(["o.json", "sky.png"], Directory.GetFileSystemEntries(outside).Select(Path.GetFileName).Order());
            Assert.False(Directory.Exists(Path.Combine(film, "frames")) && Directory.GetFiles(Path.Combine(film, "frames"), "*.png").Length > 0);
        }
        finally
        {
            Directory.Delete(outside, recursive: true);
        }
    }
}
