using System.CommandLine;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray video CONTROL</c>: the finished frames, in order, at the control file's frame rate, as an H.264 MP4
/// (yuv420p, which every player plays) through ffmpeg. The PNGs are piped to ffmpeg in order, so frame numbers
/// need not be consecutive (0, 57, 114, ...) and no pattern or temporary copies are needed.
/// </summary>
public sealed class VideoCommand : Command
{
    /// <summary>What to install when ffmpeg is missing.</summary>
    public const string InstallHint = "install ffmpeg (Debian/Ubuntu: apt-get install ffmpeg; Windows: winget install Gyan.FFmpeg, or ffmpeg.exe from ffmpeg.org on PATH; macOS: brew install ffmpeg) or give --ffmpeg PATH";

    /// <summary>Creates the command.</summary>
    public VideoCommand()
        : base("video", "Assemble a control file's finished frames into an H.264 MP4 (yuv420p) through ffmpeg, at its frame rate.")
    {
        Arguments.Add(ControlArgument);
        Options.Add(OutputOption);
        Options.Add(AllowGapsOption);
        Options.Add(CrfOption);
        Options.Add(FfmpegOption);
        Options.Add(AllowOutsideOption);
        SetAction(Execute);
    }

    /// <summary>Gets the control file argument.</summary>
    public Argument<FileInfo> ControlArgument { get; } = new("CONTROL_FILE") { Description = "The control file whose frames to assemble." };

    /// <summary>Gets --output.</summary>
    public Option<FileInfo?> OutputOption { get; } = new("--output", "-o") { Description = "The MP4 to write (default: the control file's name with .mp4). Written to a temporary file, then renamed into place.", HelpName = "FILE.mp4" };

    /// <summary>Gets --allow-gaps.</summary>
    public Option<bool> AllowGapsOption { get; } = new("--allow-gaps") { Description = "Assemble the frames that are finished, leaving out the others (default: missing frames are an error that lists them)." };

    /// <summary>Gets --crf.</summary>
    public Option<int> CrfOption { get; } = new("--crf") { Description = "x264 quality, 0 (lossless) to 51; 18 looks lossless to most eyes.", DefaultValueFactory = _ => 18 };

    /// <summary>Gets --ffmpeg.</summary>
    public Option<string> FfmpegOption { get; } = new("--ffmpeg") { Description = "The ffmpeg program.", DefaultValueFactory = _ => "ffmpeg", HelpName = "PATH" };

    /// <summary>Gets --allow-outside.</summary>
    public Option<bool> AllowOutsideOption { get; } = new("--allow-outside") { Description = "Trust the control file to name an output folder outside its own folder." };

    /// <summary>Reads a control file's frames for a film, naming what is missing unless gaps are allowed.</summary>
    /// <param name="control">The control file.</param>
    /// <param name="allowGaps">Leave missing frames out instead of failing.</param>
    /// <param name="allowOutside">Trust the file's output folder.</param>
    /// <returns>The job and its frames.</returns>
    internal static (RenderJob Job, FilmFrames Frames) Frames(FileInfo control, bool allowGaps, bool allowOutside)
    {
        try
        {
            var store = new ControlStore(control.FullName);
            ControlFile file = store.Read();
            RenderJob job = RenderJob.Compile(file, store.Path, allowOutside);
            FilmFrames frames = FilmFrames.Of(job, file);
            if (frames.Present.Count == 0)
            {
                throw new UsageException($"{store.Path}: no frame is finished yet");
            }

            if (frames.Missing.Count > 0 && !allowGaps)
            {
                throw new UsageException(string.Create(CultureInfo.InvariantCulture,
                    $"{store.Path}: {frames.Missing.Count} of {file.Frames.Count} frames are not finished or have no PNG: {frames.MissingRanges()} (render them, or give --allow-gaps)"));
            }

            return (job, frames);
        }
        catch (ControlFileException e)
        {
            throw new UsageException(e.Message, e);
        }
    }

    private int Execute(ParseResult parse)
    {
        FileInfo control = parse.GetValue(ControlArgument)!;
        int crf = parse.GetValue(CrfOption);
        if (crf is < 0 or > 51)
        {
            throw new UsageException("--crf: must be from 0 to 51");
        }

        FileInfo target = parse.GetValue(OutputOption) ?? new FileInfo(Path.ChangeExtension(control.FullName, ".mp4"));
        OutputFiles.Check("--output", target);
        (RenderJob job, FilmFrames frames) = Frames(control, parse.GetValue(AllowGapsOption), parse.GetValue(AllowOutsideOption));
        string ffmpeg = parse.GetValue(FfmpegOption)!;
        TextWriter output = parse.InvocationConfiguration.Output;
        AtomicFile.WriteVia(target.FullName, temp => Encode(ffmpeg, job.Fps, crf, frames, temp, output));
        output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{target.FullName}: {frames.Present.Count} frames at {job.Fps} fps ({frames.Present.Count / job.Fps:F1} s), H.264 yuv420p, crf {crf}{(frames.Missing.Count > 0 ? $"; left out {frames.Missing.Count} missing frames: {frames.MissingRanges()}" : string.Empty)}"));
        return GravirayCli.ExitOk;
    }

    private static void Encode(string ffmpeg, double fps, int crf, FilmFrames frames, string temp, TextWriter output)
    {
        var start = new ProcessStartInfo(ffmpeg) { UseShellExecute = false, RedirectStandardInput = true, RedirectStandardError = true };
        foreach (string arg in new[]
        {
            "-hide_banner", "-loglevel", "error", "-y",
            "-f", "image2pipe", "-framerate", fps.ToString("R", CultureInfo.InvariantCulture), "-c:v", "png", "-i", "pipe:0",

            // x264 with yuv420p needs even sides; a frame of odd size gets one black row or column.
            "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v", "libx264", "-preset", "medium", "-crf", crf.ToString(CultureInfo.InvariantCulture), "-pix_fmt", "yuv420p",
            "-movflags", "+faststart", "-f", "mp4", temp,
        })
        {
            start.ArgumentList.Add(arg);
        }

        Process process;
        try
        {
            process = Process.Start(start) ?? throw new UsageException($"--ffmpeg: could not start {ffmpeg}; {InstallHint}");
        }
        catch (System.ComponentModel.Win32Exception e)
        {
            throw new UsageException($"--ffmpeg: {ffmpeg} not found ({e.Message}); {InstallHint}", e);
        }

        using (process)
        {
            System.Threading.Tasks.Task<string> errors = process.StandardError.ReadToEndAsync();
            Stream stdin = process.StandardInput.BaseStream;
            int written = LongTask.Run(output, string.Create(CultureInfo.InvariantCulture, $"encoding {frames.Present.Count} frames"), progress =>
            {
                int count = 0;
                try
                {
                    foreach ((int _, string png) in frames.Present)
                    {
                        stdin.Write(FileKinds.ReadBounded(png, 1L << 30));
                        progress((double)++count / frames.Present.Count);
                    }

                    stdin.Close();
                }
                catch (IOException)
                {
                    // ffmpeg stopped reading: its own message below says why.
                }

                process.WaitForExit();
                return count;
            });

            if (process.ExitCode != 0)
            {
                throw new IOException(string.Create(CultureInfo.InvariantCulture, $"ffmpeg failed (exit code {process.ExitCode}) after {written} frames: {errors.Result.Trim()}"));
            }
        }
    }
}
