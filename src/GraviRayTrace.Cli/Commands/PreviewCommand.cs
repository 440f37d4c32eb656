using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;
using SixLabors.ImageSharp.Processing;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray preview CONTROL</c>: a quick look at a film without ffmpeg, through ImageSharp: an animated GIF of
/// frames spread along it and a contact sheet of thumbnails in order (left to right, then down).
/// </summary>
public sealed class PreviewCommand : Command
{
    /// <summary>Creates the command.</summary>
    public PreviewCommand()
        : base("preview", "An animated GIF and a contact sheet of a control file's finished frames (no ffmpeg needed).")
    {
        Arguments.Add(ControlArgument);
        Options.Add(GifOption);
        Options.Add(SheetOption);
        Options.Add(GifFramesOption);
        Options.Add(GifWidthOption);
        Options.Add(ThumbsOption);
        Options.Add(ColumnsOption);
        Options.Add(ThumbWidthOption);
        Options.Add(AllowOutsideOption);
        Options.Add(FpsOption);
        SetAction(Execute);
    }

    /// <summary>Gets the control file argument.</summary>
    public Argument<FileInfo> ControlArgument { get; } = new("CONTROL_FILE") { Description = "The control file whose finished frames to show (missing frames are left out)." };

    /// <summary>Gets --gif.</summary>
    public Option<FileInfo?> GifOption { get; } = new("--output", "-o", "--gif") { Description = "The animated GIF to write (default: the control file's name with -preview.gif); the contact sheet goes to --sheet.", HelpName = "FILE.gif" };

    /// <summary>Gets --sheet.</summary>
    public Option<FileInfo?> SheetOption { get; } = new("--sheet") { Description = "The contact sheet to write (default: the control file's name with -sheet.png).", HelpName = "FILE.png" };

    /// <summary>Gets --gif-frames.</summary>
    public Option<int> GifFramesOption { get; } = new("--gif-frames") { Description = "Frames in the GIF, spread evenly along the film; each shows for as long as the frames it stands for.", DefaultValueFactory = _ => 100 };

    /// <summary>Gets --gif-width.</summary>
    public Option<int> GifWidthOption { get; } = new("--gif-width") { Description = "The GIF's width in pixels (height to scale).", DefaultValueFactory = _ => 320 };

    /// <summary>Gets --thumbs.</summary>
    public Option<int> ThumbsOption { get; } = new("--thumbs") { Description = "Thumbnails on the contact sheet, spread evenly from the first frame to the last.", DefaultValueFactory = _ => 12 };

    /// <summary>Gets --columns.</summary>
    public Option<int> ColumnsOption { get; } = new("--columns") { Description = "Thumbnails a row.", DefaultValueFactory = _ => 4 };

    /// <summary>Gets --thumb-width.</summary>
    public Option<int> ThumbWidthOption { get; } = new("--thumb-width") { Description = "A thumbnail's width in pixels.", DefaultValueFactory = _ => 240 };

    /// <summary>Gets --fps.</summary>
    public Option<double?> FpsOption { get; } = new("--fps") { Description = "Frames per second the GIF plays the film at (default: the control file's rate).", HelpName = "NUMBER" };

    /// <summary>Gets --allow-outside.</summary>
    public Option<bool> AllowOutsideOption { get; } = new("--allow-outside") { Description = "Trust the control file to name an output folder outside its own folder." };

    /// <summary>Checks a whole-number option's range.</summary>
    /// <param name="option">The option.</param>
    /// <param name="value">Its value.</param>
    /// <param name="low">The least allowed.</param>
    /// <param name="high">The most allowed.</param>
    internal static void Check(string option, int value, int low, int high)
    {
        if (value < low || value > high)
        {
            throw new UsageException(string.Create(CultureInfo.InvariantCulture, $"{option}: must be from {low} to {high}"));
        }
    }

    /// <summary>A frame decoded and scaled to <paramref name="width"/>, or null (and a note) when it cannot be decoded.</summary>
    private static Image<Rgb24>? Load(int frame, string png, int width, List<string> skipped)
    {
        try
        {
            // Frames sit on a share others can write: decoded as textures are, PNG and JPEG only, within a memory bound.
            Image<Rgb24> image = Image.Load<Rgb24>(Rendering.Texture.Decoding, FileKinds.ReadBounded(png, PngCheck.MaxBytes));
            image.Mutate(x => x.Resize(width, Math.Max(1, (int)Math.Round(image.Height * (double)width / image.Width))));
            return image;
        }
        catch (Exception e) when (e is ImageFormatException or NotSupportedException or IOException or UnauthorizedAccessException)
        {
            skipped.Add(string.Create(CultureInfo.InvariantCulture, $"frame {frame}: {png} cannot be decoded ({e.Message})"));
            return null;
        }
    }

    /// <summary>A contact sheet: thumbnails left to right, then down, all at the first one's size, on dark grey.</summary>
    /// <param name="thumbs">The thumbnails (at least one).</param>
    /// <param name="columns">Thumbnails a row.</param>
    /// <returns>The sheet.</returns>
    internal static Image<Rgb24> Sheet(IReadOnlyList<Image<Rgb24>> thumbs, int columns)
    {
        int w = thumbs[0].Width, h = thumbs[0].Height, gap = 4;
        int cols = Math.Min(columns, thumbs.Count), rows = (thumbs.Count + cols - 1) / cols;
        var contact = new Image<Rgb24>((cols * (w + gap)) + gap, (rows * (h + gap)) + gap, new Rgb24(40, 40, 40));
        for (int i = 0; i < thumbs.Count; i++)
        {
            Image<Rgb24> thumb = thumbs[i];
            if (thumb.Width != w || thumb.Height != h)
            {
                thumb.Mutate(x => x.Resize(w, h));
            }

            var at = new Point(gap + ((i % cols) * (w + gap)), gap + ((i / cols) * (h + gap)));
            contact.Mutate(x => x.DrawImage(thumb, at, 1f));
        }

        return contact;
    }

    private int Execute(ParseResult parse)
    {
        FileInfo control = parse.GetValue(ControlArgument)!;
        int gifFrames = parse.GetValue(GifFramesOption), gifWidth = parse.GetValue(GifWidthOption);
        int thumbs = parse.GetValue(ThumbsOption), columns = parse.GetValue(ColumnsOption), thumbWidth = parse.GetValue(ThumbWidthOption);
        Check("--gif-frames", gifFrames, 1, 1000);
        Check("--gif-width", gifWidth, 16, 1920);
        Check("--thumbs", thumbs, 1, 400);
        Check("--columns", columns, 1, 40);
        Check("--thumb-width", thumbWidth, 16, 1920);
        FileInfo gif = parse.GetValue(GifOption) ?? new FileInfo(Path.ChangeExtension(control.FullName, null) + "-preview.gif");
        FileInfo sheet = parse.GetValue(SheetOption) ?? new FileInfo(Path.ChangeExtension(control.FullName, null) + "-sheet.png");
        (RenderJob job, FilmFiles files, FilmFrames frames) = VideoCommand.Film(control, parse.GetValue(AllowOutsideOption));
        OutputFiles.Check("--output", gif, files);
        OutputFiles.Check("--sheet", sheet, files);
        if (Path.GetFullPath(gif.FullName).Equals(Path.GetFullPath(sheet.FullName), StringComparison.OrdinalIgnoreCase))
        {
            throw new UsageException($"--output, --sheet: both name {gif.FullName}; name two files");
        }

        // A preview is a quick look: frames not finished or broken are left out, and said.
        VideoCommand.CheckFrames(job, frames, allowGaps: true);
        double fps = parse.GetValue(FpsOption) ?? job.Fps;
        if (!(fps > 0 && fps <= 1000))
        {
            throw new UsageException("--fps: must be a number of frames per second above 0 and at most 1000");
        }

        var skipped = new List<string>(frames.Broken.Select(b => string.Create(CultureInfo.InvariantCulture, $"frame {b.Frame}: {b.Png} {b.Problem}")));
        IReadOnlyList<(int Frame, string Png)> shown = frames.Spread(gifFrames);

        // Each GIF frame stands for the film's frames up to the next one shown, so the GIF lasts as long as the film.
        int delay = (int)Math.Clamp(Math.Round(100.0 * frames.Present.Count / shown.Count / fps), 2, 65535);
        var animation = new Image<Rgb24>(1, 1);
        int inGif = 0;
        try
        {
            animation.Metadata.GetGifMetadata().RepeatCount = 0;
            foreach ((int frame, string png) in shown)
            {
                using Image<Rgb24>? image = Load(frame, png, gifWidth, skipped);
                if (image is null)
                {
                    continue;
                }

                if (inGif == 0)
                {
                    // The first frame decoded sets the GIF's size; the 1 x 1 frame it was made with goes.
                    animation.Dispose();
                    animation = new Image<Rgb24>(image.Width, image.Height);
                    animation.Metadata.GetGifMetadata().RepeatCount = 0;
                    animation.Frames.AddFrame(image.Frames.RootFrame).Metadata.GetGifMetadata().FrameDelay = delay;
                    animation.Frames.RemoveFrame(0);
                    inGif++;
                    continue;
                }

                image.Mutate(x => x.Resize(animation.Width, animation.Height));
                animation.Frames.AddFrame(image.Frames.RootFrame).Metadata.GetGifMetadata().FrameDelay = delay;
                inGif++;
            }

            if (inGif == 0 && animation.Height == 1)
            {
                throw new UsageException($"{job.Path}: none of the frames could be decoded: {string.Join("; ", skipped.Take(5))}");
            }

            AtomicFile.Write(gif.FullName, s => animation.SaveAsGif(s));
        }
        finally
        {
            animation.Dispose();
        }

        IReadOnlyList<(int Frame, string Png)> sampled = frames.Spread(thumbs);
        var images = new List<Image<Rgb24>>();
        var onSheet = new List<int>();
        try
        {
            foreach ((int frame, string png) in sampled)
            {
                if (Load(frame, png, thumbWidth, skipped) is Image<Rgb24> image)
                {
                    images.Add(image);
                    onSheet.Add(frame);
                }
            }

            if (images.Count == 0)
            {
                throw new UsageException($"{job.Path}: none of the frames for the sheet could be decoded: {string.Join("; ", skipped.Take(5))}");
            }

            using Image<Rgb24> contact = Sheet(images, columns);
            AtomicFile.Write(sheet.FullName, s => contact.SaveAsPng(s));
        }
        finally
        {
            foreach (Image<Rgb24> image in images)
            {
                image.Dispose();
            }
        }

        string[] notes = skipped.Distinct().ToArray();
        parse.InvocationConfiguration.Output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{gif.FullName}: {Words.Plural(inGif, "frame")} at {delay / 100.0:F2} s each; {sheet.FullName}: frames {string.Join(", ", onSheet)}{(frames.Missing.Count > 0 ? $" ({Words.Plural(frames.Missing.Count, "frame")} not finished left out)" : string.Empty)}{(notes.Length > 0 ? $"; left out {Words.Plural(notes.Length, "broken frame")}: {string.Join("; ", notes.Take(5))}" : string.Empty)}"));
        return GravirayCli.ExitOk;
    }
}
