using System;
using System.CommandLine;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Threading.Tasks;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray video CONTROL</c>: the finished frames, in order, at the control file's frame rate, as an H.264 MP4
/// (yuv420p, which every player plays) through ffmpeg. The PNGs are piped to ffmpeg in order, so frame numbers
/// need not be consecutive (0, 57, 114, ...) and no pattern or temporary copies are needed.
/// </summary>
public sealed class VideoCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>What to install when ffmpeg is missing.</summary>
    public const string InstallHint = "install ffmpeg (Debian/Ubuntu: apt-get install ffmpeg; Windows: winget install Gyan.FFmpeg, or ffmpeg.exe from ffmpeg.org on PATH; macOS: brew install ffmpeg) or give --ffmpeg PATH";

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public VideoCommand(Terminal? terminal = null)
        : base("video", "Assemble a control file's finished frames into an H.264 MP4 (yuv420p) through ffmpeg, at its frame rate.")
    {
        _terminal = terminal ?? Terminal.Redirected;
        Arguments.Add(ControlArgument);
        Options.Add(OutputOption);
        Options.Add(AllowGapsOption);
        Options.Add(CrfOption);
        Options.Add(FfmpegOption);
        Options.Add(AllowOutsideOption);
        Options.Add(FpsOption);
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

    /// <summary>Gets --fps.</summary>
    public Option<double?> FpsOption { get; } = new("--fps") { Description = "Frames per second of the video (default: the control file's rate); a lower rate makes a slower draft of the same frames.", HelpName = "NUMBER" };

    /// <summary>Reads a control file's film: its job, its files (which no output may replace) and its frames.</summary>
    /// <param name="control">The control file.</param>
    /// <param name="allowOutside">Trust the file's output folder.</param>
    /// <returns>The job, its files and its frames.</returns>
    internal static (RenderJob Job, FilmFiles Files, FilmFrames Frames) Film(FileInfo control, bool allowOutside)
    {
        var store = new ControlStore(control.FullName);
        ControlFile file = store.Read();
        RenderJob job = RenderJob.Compile(file, store.Path, allowOutside);
        return (job, FilmFiles.Of(job, file), FilmFrames.Of(job, file));
    }

    /// <summary>
    /// The frames a film can be assembled from: every frame when each is a whole PNG of the film's size, else an
    /// error naming what is missing or broken, unless gaps are allowed (then those are left out, and said).
    /// </summary>
    /// <param name="job">The job.</param>
    /// <param name="frames">Its frames.</param>
    /// <param name="allowGaps">Leave missing and broken frames out instead of failing.</param>
    /// <exception cref="UsageException">No frame can be used, or some cannot and gaps are not allowed.</exception>
    internal static void CheckFrames(RenderJob job, FilmFrames frames, bool allowGaps)
    {
        int all = frames.Present.Count + frames.Missing.Count + frames.Broken.Count;
        if (frames.Broken.Count > 0 && !allowGaps)
        {
            throw new UsageException(string.Create(CultureInfo.InvariantCulture,
                $"{job.Path}: {Words.Plural(frames.Broken.Count, "finished frame")} of {all} {(frames.Broken.Count == 1 ? "is" : "are")} not a whole PNG of the film's {job.Render.Width} x {job.Render.Height}: {frames.BrokenList()} (control reset --broken returns them to pending; or give --allow-gaps to leave them out)"));
        }

        if (frames.Present.Count == 0)
        {
            throw new UsageException(frames.Finished == 0 ? $"{job.Path}: no frame is finished yet"
                : !Directory.Exists(job.OutputFolder) ? $"{job.Path}: {Words.Plural(frames.Finished, "frame")} {(frames.Finished == 1 ? "is" : "are")} marked finished, but the output folder {job.OutputFolder} does not exist (was it moved or deleted? control reset --broken returns the frames to pending)"
                : frames.Broken.Count > 0 ? $"{job.Path}: no finished frame is a whole PNG of the film's size: {frames.BrokenList()}"
                : $"{job.Path}: no finished frame has its PNG in {job.OutputFolder} (control reset --broken returns them to pending)");
        }

        if (frames.Missing.Count > 0 && !allowGaps)
        {
            throw new UsageException(string.Create(CultureInfo.InvariantCulture,
                $"{job.Path}: {frames.Missing.Count} of {Words.Plural(all, "frame")} {(frames.Missing.Count == 1 ? "is" : "are")} not finished or {(frames.Missing.Count == 1 ? "has" : "have")} no PNG: {frames.MissingRanges()} (render them, or give --allow-gaps)"));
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

        double? fpsGiven = parse.GetValue(FpsOption);
        if (fpsGiven is double f && !(f > 0 && f <= 1000))
        {
            throw new UsageException("--fps: must be a number of frames per second above 0 and at most 1000");
        }

        FileInfo target = parse.GetValue(OutputOption) ?? new FileInfo(Path.ChangeExtension(control.FullName, ".mp4"));
        bool allowGaps = parse.GetValue(AllowGapsOption);
        (RenderJob job, FilmFiles files, FilmFrames frames) = Film(control, parse.GetValue(AllowOutsideOption));
        OutputFiles.Check("--output", target, files);
        CheckFrames(job, frames, allowGaps);
        double fps = fpsGiven ?? job.Fps;
        string ffmpeg = parse.GetValue(FfmpegOption)!;
        TextWriter output = parse.InvocationConfiguration.Output;
        var encoder = new Encoder(_terminal, ffmpeg, fps, crf, job.Render.Width, job.Render.Height, allowGaps, EnvironmentFaultHook.FromEnvironment());
        AtomicFile.WriteVia(target.FullName, temp => encoder.Encode(frames.Present, temp, output));

        var left = new System.Collections.Generic.List<string>();
        if (frames.Missing.Count > 0)
        {
            left.Add($"left out {Words.Plural(frames.Missing.Count, "missing frame")}: {frames.MissingRanges()}");
        }

        if (frames.Broken.Count + encoder.Undecodable.Count > 0)
        {
            left.Add($"left out {Words.Plural(frames.Broken.Count + encoder.Undecodable.Count, "broken frame")}: {string.Join("; ", frames.Broken.Select(b => $"frame {b.Frame}: {b.Png} {b.Problem}").Concat(encoder.Undecodable).Take(5))}");
        }

        output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{target.FullName}: {Words.Plural(encoder.Encoded, "frame")} at {fps} fps ({encoder.Encoded / fps:F1} s), H.264 yuv420p, crf {crf}{(left.Count > 0 ? "; " + string.Join("; ", left) : string.Empty)}"));
        return GravirayCli.ExitOk;
    }

    /// <summary>
    /// Feeds ffmpeg the frames as raw RGB, each decoded here first, so that ffmpeg gets exactly the frames given: a
    /// PNG ffmpeg could not decode would otherwise be dropped without a word and move every later frame earlier.
    /// Then checks what ffmpeg wrote (its frame count, from the MP4's own index) before the caller renames it.
    /// </summary>
    private sealed class Encoder(Terminal terminal, string ffmpeg, double fps, int crf, int width, int height, bool allowGaps, IFaultHook faults)
    {
        /// <summary>Gets the frames ffmpeg was given.</summary>
        public int Encoded { get; private set; }

        /// <summary>Gets the frames that passed the header check but could not be decoded (with --allow-gaps).</summary>
        public System.Collections.Generic.List<string> Undecodable { get; } = [];

        public void Encode(System.Collections.Generic.IReadOnlyList<(int Frame, string Png)> frames, string temp, TextWriter output)
        {
            using Process process = Start(temp);
            Task<string> errors = process.StandardError.ReadToEndAsync();
            bool fed = false;
            try
            {
                Encoded = LongTask.Run(terminal, output, $"encoding {Words.Plural(frames.Count, "frame")}", progress => Feed(process, frames, progress));
                fed = true;
                process.WaitForExit();
            }
            finally
            {
                if (!fed)
                {
                    // A frame that cannot be read ends the run: ffmpeg must not go on (or wait for ever for its input),
                    // nor finish its temporary file after it was removed.
                    Stop(process);
                }
            }

            if (process.ExitCode != 0)
            {
                throw new IOException(string.Create(CultureInfo.InvariantCulture, $"ffmpeg failed (exit code {process.ExitCode}) after {Words.Plural(Encoded, "frame")}: {errors.Result.Trim()}"));
            }

            if (!File.Exists(temp))
            {
                throw new UsageException($"--ffmpeg: {ffmpeg} exited 0 but wrote no video (is it ffmpeg?); nothing was written");
            }

            using (var written = new FileStream(temp, FileMode.Open, FileAccess.ReadWrite, FileShare.Read))
            {
                // ffmpeg does not fsync: the rename must not put a file the next power cut empties over the old one.
                written.Flush(flushToDisk: true);
            }

            long counted;
            try
            {
                counted = Mp4Check.VideoFrames(temp);
            }
            catch (InvalidDataException e)
            {
                throw new IOException($"ffmpeg exited 0, but what it wrote is not a whole MP4 ({e.Message}; is the disk full?); the old video, if any, was left as it was", e);
            }

            if (counted != Encoded)
            {
                throw new IOException(string.Create(CultureInfo.InvariantCulture, $"ffmpeg wrote {Words.Plural(counted, "frame")} of the {Encoded} it was given (is the disk full?); the old video, if any, was left as it was"));
            }
        }

        private static void Stop(Process process)
        {
            try
            {
                process.StandardInput.Close();
            }
            catch (IOException)
            {
                // Already gone.
            }

            try
            {
                if (!process.HasExited)
                {
                    process.Kill(entireProcessTree: true);
                }
            }
            catch (InvalidOperationException)
            {
                // Exited between the check and the kill.
            }

            process.WaitForExit();
        }

        private Process Start(string temp)
        {
            var start = new ProcessStartInfo(ffmpeg) { UseShellExecute = false, RedirectStandardInput = true, RedirectStandardError = true };
            foreach (string arg in new[]
            {
                "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", string.Create(CultureInfo.InvariantCulture, $"{width}x{height}"),
                "-framerate", fps.ToString("R", CultureInfo.InvariantCulture), "-i", "pipe:0",

                // x264 with yuv420p needs even sides; a frame of odd size gets one black row or column.
                "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-c:v", "libx264", "-preset", "medium", "-crf", crf.ToString(CultureInfo.InvariantCulture), "-pix_fmt", "yuv420p",
                "-movflags", "+faststart", "-f", "mp4", temp,
            })
            {
                start.ArgumentList.Add(arg);
            }

            try
            {
                return Process.Start(start) ?? throw new UsageException($"--ffmpeg: could not start {ffmpeg}; {InstallHint}");
            }
            catch (System.ComponentModel.Win32Exception e)
            {
                // ENOENT (2) or ERROR_FILE_NOT_FOUND: not there; anything else (EACCES, ENOEXEC): there, but no program.
                bool there = File.Exists(ffmpeg) || (Path.GetFileName(ffmpeg) != ffmpeg && Directory.Exists(ffmpeg));
                throw new UsageException(there || e.NativeErrorCode is not 2
                    ? $"--ffmpeg: {ffmpeg} cannot be run ({e.Message}): it must be the ffmpeg program; {InstallHint}"
                    : $"--ffmpeg: {ffmpeg} not found ({e.Message}); {InstallHint}", e);
            }
        }

        private int Feed(Process process, System.Collections.Generic.IReadOnlyList<(int Frame, string Png)> frames, Action<double> progress)
        {
            Stream stdin = process.StandardInput.BaseStream;
            byte[] pixels = new byte[checked(width * height * 3)];
            int count = 0, done = 0;
            foreach ((int frame, string png) in frames)
            {
                if (!Decode(frame, png, pixels))
                {
                    progress((double)++done / frames.Count);
                    continue;
                }

                try
                {
                    stdin.Write(pixels);
                }
                catch (IOException)
                {
                    // ffmpeg stopped reading: it has exited or will, and its own message says why.
                    stdin = Stream.Null;
                    break;
                }

                count++;
                progress((double)++done / frames.Count);
            }

            try
            {
                process.StandardInput.Close();
            }
            catch (IOException)
            {
                // ffmpeg is gone already; its exit code tells.
            }

            return count;
        }

        /// <summary>A frame's pixels, checked again (it may have changed since the film was read) and decoded.</summary>
        /// <returns>False when it is broken and gaps are allowed (it is then left out); a read error always throws.</returns>
        private bool Decode(int frame, string png, byte[] pixels)
        {
            string? problem = PngCheck.Problem(png, width, height);
            if (problem is null)
            {
                byte[] bytes;
                try
                {
                    faults.BeforeRead(png);
                    bytes = FileKinds.ReadBounded(png, PngCheck.MaxBytes);
                }
                catch (Exception e) when (e is IOException or UnauthorizedAccessException)
                {
                    throw new IOException($"frame {frame}: {png} could not be read ({e.Message}); nothing was written", e);
                }

                try
                {
                    using Image<Rgb24> image = Image.Load<Rgb24>(Rendering.Texture.Decoding, bytes);
                    if (image.Width == width && image.Height == height)
                    {
                        image.CopyPixelDataTo(pixels);
                        return true;
                    }

                    problem = string.Create(CultureInfo.InvariantCulture, $"is {image.Width} x {image.Height}, not the film's {width} x {height}");
                }
                catch (Exception e) when (e is ImageFormatException or NotSupportedException)
                {
                    problem = $"cannot be decoded ({e.Message})";
                }
            }

            if (!allowGaps)
            {
                throw new UsageException($"frame {frame}: {png} {problem} (control reset --broken returns it to pending; or give --allow-gaps to leave it out); nothing was written");
            }

            Undecodable.Add($"frame {frame}: {png} {problem}");
            return false;
        }
    }
}
