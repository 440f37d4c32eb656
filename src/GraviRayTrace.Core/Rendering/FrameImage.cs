using System;
using System.IO;
using GraviRayTrace.IO;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;

namespace GraviRayTrace.Rendering;

/// <summary>Frames as 8-bit sRGB images and PNG files.</summary>
public static class FrameImage
{
    /// <summary>Encodes a frame as an sRGB image (linear light clamped to [0, 1]).</summary>
    /// <param name="frame">The frame.</param>
    /// <returns>The image; the caller disposes it.</returns>
    public static Image<Rgb24> ToImage(Frame frame)
    {
        ArgumentNullException.ThrowIfNull(frame);
        var image = new Image<Rgb24>(frame.Width, frame.Height);
        image.ProcessPixelRows(rows =>
        {
            for (int y = 0; y < rows.Height; y++)
            {
                Span<Rgb24> row = rows.GetRowSpan(y);
                for (int x = 0; x < row.Length; x++)
                {
                    Rgb c = frame.Pixels[(y * frame.Width) + x];
                    row[x] = new Rgb24(Srgb.ToCode(c.R), Srgb.ToCode(c.G), Srgb.ToCode(c.B));
                }
            }
        });
        return image;
    }

    /// <summary>Writes a frame as PNG: to a temporary file, flushed, then renamed into place.</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="path">The target.</param>
    /// <param name="faults">A test's fault hook (null: none).</param>
    /// <param name="record">How the frame was made, written into the PNG's text chunks (null: none).</param>
    /// <param name="commit">Runs the final rename, or refuses it (see <see cref="AtomicFile.Write"/>).</param>
    public static void SavePng(Frame frame, string path, IFaultHook? faults = null, FrameRecord? record = null, Func<Action, bool>? commit = null)
    {
        using Image<Rgb24> image = ToImage(frame);
        record?.WriteTo(image);
        AtomicFile.Write(path, stream => image.SaveAsPng(stream), faults, commit);
    }

    /// <summary>Writes the frame as PNG to a stream (standard output, say).</summary>
    /// <param name="frame">The frame.</param>
    /// <param name="stream">Where to write.</param>
    /// <param name="record">How the frame was made, written into the PNG's text chunks (null: none).</param>
    public static void WritePng(Frame frame, Stream stream, FrameRecord? record = null)
    {
        using Image<Rgb24> image = ToImage(frame);
        record?.WriteTo(image);
        image.SaveAsPng(stream);
        stream.Flush();
    }
}
