using System;
using System.Buffers.Binary;
using System.Globalization;
using System.IO;

namespace GraviRayTrace.IO;

/// <summary>
/// A cheap check that a file is a whole PNG of a given size without decoding it: a regular file (not a link), the
/// PNG signature, an IHDR chunk with the width and height, and the IEND chunk at the very end (so a file cut short
/// by a full disk or a killed copy is caught). Reads 33 bytes at the start and 12 at the end.
/// </summary>
/// <remarks>
/// What a frame of a film must pass before <c>control status</c> counts it finished or <c>video</c> encodes it. The
/// pixel data between the two ends is not read here: a decoder finds damage there (<c>video</c> decodes every frame).
/// </remarks>
public static class PngCheck
{
    /// <summary>The most a frame may be (a 16384 x 16384 RGB PNG stored uncompressed is 768 MiB).</summary>
    public const long MaxBytes = 1L << 30;

    private static ReadOnlySpan<byte> Signature => [0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A];

    private static ReadOnlySpan<byte> End => [0, 0, 0, 0, 0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82];

    /// <summary>What is wrong with a path as a PNG of <paramref name="width"/> x <paramref name="height"/>.</summary>
    /// <param name="path">The file.</param>
    /// <param name="width">The width it must have.</param>
    /// <param name="height">The height it must have.</param>
    /// <returns>Null when it passes, else the problem, phrased to follow the path ("is empty", ...).</returns>
    public static string? Problem(string path, int width, int height)
    {
        ArgumentNullException.ThrowIfNull(path);
        FileKind kind = FileKinds.Of(path, followLinks: false);
        switch (kind)
        {
            case FileKind.Regular:
                break;
            case FileKind.Missing:
                return "not found";
            case FileKind.SymbolicLink or FileKind.LinkLoop:
                return "is a symbolic link; a frame must be a regular file (a link could publish any image)";
            case FileKind.Directory:
                return "is a folder, not a PNG";
            default:
                return "is a FIFO, device or socket, not a PNG";
        }

        try
        {
            using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.ReadWrite | FileShare.Delete, 1);
            long length = stream.Length;
            if (length == 0)
            {
                return "is empty";
            }

            if (length > MaxBytes)
            {
                return string.Create(CultureInfo.InvariantCulture, $"is larger than {MaxBytes >> 20} MiB");
            }

            Span<byte> head = stackalloc byte[33];
            int read = stream.ReadAtLeast(head, head.Length, throwOnEndOfStream: false);
            if (read < 8 || !head[..8].SequenceEqual(Signature))
            {
                return string.Create(CultureInfo.InvariantCulture, $"is not a PNG ({length} bytes, without the PNG signature)");
            }

            if (read < head.Length || BinaryPrimitives.ReadUInt32BigEndian(head[8..]) != 13 || !head[12..16].SequenceEqual("IHDR"u8))
            {
                return string.Create(CultureInfo.InvariantCulture, $"is a damaged PNG ({length} bytes, no image header)");
            }

            long w = BinaryPrimitives.ReadUInt32BigEndian(head[16..]), h = BinaryPrimitives.ReadUInt32BigEndian(head[20..]);
            if (w != width || h != height)
            {
                return string.Create(CultureInfo.InvariantCulture, $"is {w} x {h}, not the film's {width} x {height}");
            }

            Span<byte> tail = stackalloc byte[12];
            stream.Seek(-tail.Length, SeekOrigin.End);
            if (length < head.Length + tail.Length || stream.ReadAtLeast(tail, tail.Length, throwOnEndOfStream: false) != tail.Length || !tail.SequenceEqual(End))
            {
                return string.Create(CultureInfo.InvariantCulture, $"is a truncated PNG ({length} bytes, no end chunk)");
            }

            return null;
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            return "cannot be read: " + e.Message;
        }
    }
}
