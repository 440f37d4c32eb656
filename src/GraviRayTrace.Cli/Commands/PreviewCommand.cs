using System;
using System.Collections.Generic;
using System.CommandLine;
using System.Globalization;
using System.IO;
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
        SetAction(Execute);
    }

    /// <summary>Gets the control file argument.</summary>
    public Argument<FileInfo> ControlArgument { get; } = new("CONTROL_FILE") { Description = "The control file whose finished frames to show (missing frames are left out)." };

    /// <summary>Gets --gif.</summary>
    public Option<FileInfo?> GifOption { get; } = new("--gif") { Description = "The animated GIF to write (default: the control file's name with -preview.gif).", HelpName = "FILE.gif" };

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

    private static Image<Rgb24> Load(string png, int width)
    {
        // Frames sit on a share others can write: decoded as textures are, PNG and JPEG only, within a memory bound.
        Image<Rgb24> image = Image.Load<Rgb24>(Rendering.Texture.Decoding, FileKinds.ReadBounded(png, 1L << 30));
        image.Mutate(x => x.Resize(width, Math.Max(1, (int)Math.Round(image.Height * (double)width / image.Width))));
        return image;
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
        OutputFiles.Check("--gif", gif);
        OutputFiles.Check("--sheet", sheet);
        (RenderJob job, FilmFrames frames) = VideoCommand.Frames(control, allowGaps: true, parse.GetValue(AllowOutsideOption));

        IReadOnlyList<(int Frame, string Png)> shown = frames.Spread(gifFrames);

        // Each GIF frame stands for the film's frames up to the next one shown, so the GIF lasts as long as the film.
        int delay = (int)Math.Clamp(Math.Round(100.0 * frames.Present.Count / shown.Count / job.Fps), 2, 65535);
        using (Image<Rgb24> first = Load(shown[0].Png, gifWidth))
        using (var animation = new Image<Rgb24>(first.Width, first.Height))
        {
            animation.Metadata.GetGifMetadata().RepeatCount = 0;
            foreach ((int _, string png) in shown)
            {
                using Image<Rgb24> frame = Load(png, gifWidth);
                frame.Mutate(x => x.Resize(first.Width, first.Height));
                ImageFrame<Rgb24> added = animation.Frames.AddFrame(frame.Frames.RootFrame);
                added.Metadata.GetGifMetadata().FrameDelay = delay;
            }

            animation.Frames.RemoveFrame(0); // the blank frame the image was made with
            AtomicFile.Write(gif.FullName, s => animation.SaveAsGif(s));
        }

        IReadOnlyList<(int Frame, string Png)> sampled = frames.Spread(thumbs);
        var images = new List<Image<Rgb24>>();
        try
        {
            foreach ((int _, string png) in sampled)
            {
                images.Add(Load(png, thumbWidth));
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

        parse.InvocationConfiguration.Output.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"{gif.FullName}: {shown.Count} frames at {delay / 100.0:F2} s each; {sheet.FullName}: frames {string.Join(", ", System.Linq.Enumerable.Select(sampled, s => s.Frame))}{(frames.Missing.Count > 0 ? $" ({frames.Missing.Count} frames not finished were left out)" : string.Empty)}"));
        return GravirayCli.ExitOk;
    }
}
