using System;
using System.Diagnostics;
using System.IO;
using System.Linq;
using SixLabors.ImageSharp;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>
/// Runs only where ffmpeg and ffprobe are on PATH (.ci/run installs Debian's ffmpeg); elsewhere the test is reported as
/// skipped with what to install, so the README's test command passes on a machine with only the .NET SDK.
/// </summary>
public sealed class FfmpegFactAttribute : FactAttribute
{
    public FfmpegFactAttribute()
    {
        if (!OnPath("ffmpeg") || !OnPath("ffprobe"))
        {
            Skip = "needs ffmpeg and ffprobe on PATH (Debian/Ubuntu: apt-get install ffmpeg; Windows: winget install Gyan.FFmpeg; macOS: brew install ffmpeg); .ci/run installs them";
        }
    }

    public static bool OnPath(string tool) =>
        (Environment.GetEnvironmentVariable("PATH") ?? string.Empty).Split(Path.PathSeparator)
            .Any(d => d.Length > 0 && (File.Exists(Path.Combine(d, tool)) || File.Exists(Path.Combine(d, tool + ".exe"))));
}

/// <summary>The film assembled: through ffmpeg (which .ci/run installs from Debian) and, without it, as a GIF and a contact sheet.</summary>
[Collection("worker processes")]
public sealed class VideoCommandTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-video-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Control => Path.Combine(_folder, "f.control");

    /// <summary>Five frames numbered 0, 57, ... 228 (not consecutive, as the film's are), 33 x 25 (odd sides) at 10 fps.</summary>
    private void RenderFilm(string frames = "0-228:57")
    {
        Assert.Equal(0, CliRunner.Run("control", "init", Control, "--width", "33", "--height", "25", "--quality", "Low", "--fps", "10", "--frames", "0-228:57").ExitCode);
        CliRun render = CliRunner.Run("render", Control, "--frames", frames);
        Assert.True(render.ExitCode == 0, render.Error);
    }

    internal static string Probe(string video)
    {
        var start = new ProcessStartInfo("ffprobe") { RedirectStandardOutput = true, UseShellExecute = false };
        foreach (string arg in new[] { "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries", "stream=codec_name,width,height,pix_fmt,avg_frame_rate,nb_read_frames", "-of", "default=nw=1", video })
        {
            start.ArgumentList.Add(arg);
        }

        using Process probe = Process.Start(start)!;
        string text = probe.StandardOutput.ReadToEnd();
        probe.WaitForExit();
        Assert.Equal(0, probe.ExitCode);
        return text.Replace("\r", string.Empty, StringComparison.Ordinal);
    }

    [FfmpegFact]
    public void TheFinishedFramesBecomeAnH264VideoAtTheControlFilesRate()
    {
        RenderFilm();
        string video = Path.Combine(_folder, "film.mp4");
        CliRun run = CliRunner.Run("video", Control, "-o", video);
        Assert.True(run.ExitCode == 0, run.Error);
        string probe = Probe(video);
        Assert.Contains("codec_name=h264\n", probe);
        Assert.Contains("width=34\nheight=26\n", probe); // padded to even sides for yuv420p
        Assert.Contains("pix_fmt=yuv420p\n", probe);
        Assert.Contains("avg_frame_rate=10/1\n", probe);
        Assert.Contains("nb_read_frames=5\n", probe);
        Assert.Empty(Directory.GetFiles(_folder, "*.tmp", new EnumerationOptions { AttributesToSkip = 0 }));
    }

    [FfmpegFact]
    public void MissingFramesAreListedUnlessGapsAreAllowed()
    {
        RenderFilm("0,57,228");
        string video = Path.Combine(_folder, "film.mp4");
        CliRun refused = CliRunner.Run("video", Control, "-o", video);
        Assert.Equal(2, refused.ExitCode);
        Assert.Contains("2 of 5 frames are not finished or have no PNG: 114-171 (render them, or give --allow-gaps)", refused.Error);
        Assert.False(File.Exists(video));

        CliRun gaps = CliRunner.Run("video", Control, "-o", video, "--allow-gaps");
        Assert.True(gaps.ExitCode == 0, gaps.Error);
        Assert.Contains("nb_read_frames=3\n", Probe(video));
        Assert.Contains("left out 2 missing frames: 114-171", gaps.Output);
    }

    [Fact]
    public void AMissingFfmpegIsAClearErrorNamingWhatToInstall()
    {
        RenderFilm();
        CliRun run = CliRunner.Run("video", Control, "--ffmpeg", Path.Combine(_folder, "no-ffmpeg"));
        Assert.Equal(2, run.ExitCode);
        Assert.Contains("apt-get install ffmpeg", run.Error);
        Assert.False(File.Exists(Path.ChangeExtension(Control, ".mp4")));
    }

    [Fact]
    public void APreviewNeedsNoFfmpeg()
    {
        RenderFilm();
        string gif = Path.Combine(_folder, "p.gif"), sheet = Path.Combine(_folder, "s.png");
        CliRun run = CliRunner.Run("preview", Control, "--gif", gif, "--sheet", sheet, "--gif-width", "66", "--thumbs", "3", "--columns", "2", "--thumb-width", "33");
        Assert.True(run.ExitCode == 0, run.Error);
        using (Image animation = Image.Load(gif))
        {
            Assert.Equal(5, animation.Frames.Count);
            Assert.Equal(66, animation.Width);
            Assert.Equal(10, animation.Frames[1].Metadata.GetGifMetadata().FrameDelay); // 1/10 s, the film's rate
        }

        using Image contact = Image.Load(sheet);
        Assert.Equal((2 * (33 + 4)) + 4, contact.Width); // two columns of 33 with 4-pixel gaps
        Assert.Equal((2 * (25 + 4)) + 4, contact.Height); // three thumbnails: two rows
        Assert.Contains("frames 0, 114, 228", run.Output);
    }

    [FfmpegFact]
    public void TheDemoDoesTheSameEveryTimeAndNeverChangesItsTemplate()
    {
        string template = Path.Combine(_folder, "template.control");
        File.WriteAllText(template, "DefaultPath\r\ndemo-frames\r\n8 6\r\n25\r\nLow\r\n# kept\r\n4400 1\r\n5390 1\r\n");
        byte[] before = File.ReadAllBytes(template);
        string demo = Path.Combine(_folder, "demo");
        for (int run = 0; run < 2; run++)
        {
            CliRun result = CliRunner.Run("demo", "--template", template, "--output", demo);
            Assert.True(result.ExitCode == 0, result.Error);
            Assert.Contains("a fresh copy of", result.Output); // the second run starts again, not "every frame is finished"
            Assert.Contains("rendered 2 frames", result.Output);
            Assert.True(File.Exists(Path.Combine(demo, "demo-sheet.png")));
            Assert.True(File.Exists(Path.Combine(demo, "demo.mp4")));
        }

        Assert.Equal(before, File.ReadAllBytes(template));
        Assert.Matches(@"# kept\r\n4400 3 \S+ \S+Z [0-9.]+s [0-9a-f]{12}\r\n5390 3 \S+ \S+Z [0-9.]+s [0-9a-f]{12}\r\n$", File.ReadAllText(Path.Combine(demo, "demo.control")));
    }
}
