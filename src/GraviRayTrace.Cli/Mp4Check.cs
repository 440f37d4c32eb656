using System;
using System.Buffers.Binary;
using System.Globalization;
using System.IO;
using System.Text;

namespace GraviRayTrace.Cli;

/// <summary>
/// Reads an MP4's box structure (ISO/IEC 14496-12) far enough to count its video samples: the top-level boxes must
/// cover the file exactly (a file cut short by a full disk does not), with an <c>mdat</c> and a <c>moov</c> whose video
/// track (handler <c>vide</c>) gives its sample count in <c>stsz</c> (or <c>stz2</c>). What <c>video</c> checks before it
/// renames ffmpeg's output over the old film: ffmpeg has been seen to exit 0 after a failed write.
/// </summary>
internal static class Mp4Check
{
    /// <summary>The most a <c>moov</c> box is read into memory for (5,682 frames need some 60 KiB).</summary>
    private const long MaxMoov = 64L << 20;

    /// <summary>The number of video samples (frames) of an MP4.</summary>
    /// <param name="path">The file.</param>
    /// <returns>The count.</returns>
    /// <exception cref="InvalidDataException">It is not a whole MP4 with a video track.</exception>
    public static long VideoFrames(string path)
    {
        using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.Read, 1 << 12);
        long length = stream.Length, at = 0;
        bool mdat = false;
        long? frames = null;
        Span<byte> header = stackalloc byte[16];
        while (at < length)
        {
            stream.Position = at;
            (long size, string type, int headerSize) = ReadHeader(stream, header, length - at)
                ?? throw new InvalidDataException(string.Create(CultureInfo.InvariantCulture, $"a box at byte {at} is cut short (the file is {length} bytes)"));
            if (size > length - at)
            {
                throw new InvalidDataException(string.Create(CultureInfo.InvariantCulture, $"its '{type}' box at byte {at} needs {size} bytes, but only {length - at} are there: the file is cut short"));
            }

            if (type == "mdat")
            {
                mdat = true;
            }
            else if (type == "moov")
            {
                if (size > MaxMoov)
                {
                    throw new InvalidDataException("its 'moov' box is larger than 64 MiB");
                }

                byte[] moov = new byte[size - headerSize];
                stream.ReadExactly(moov);
                frames = VideoSamples(moov) ?? throw new InvalidDataException("it has no video track with a sample table");
            }

            at += size;
        }

        return !mdat ? throw new InvalidDataException("it has no media data ('mdat' box)")
            : frames ?? throw new InvalidDataException("it has no 'moov' box (the index ffmpeg writes last)");
    }

    /// <summary>A box header: size (with the 64-bit form, and 0 meaning "to the end"), type and header length.</summary>
    private static (long Size, string Type, int HeaderSize)? ReadHeader(Stream stream, Span<byte> buffer, long left)
    {
        if (left < 8 || stream.ReadAtLeast(buffer[..8], 8, throwOnEndOfStream: false) < 8)
        {
            return null;
        }

        long size = BinaryPrimitives.ReadUInt32BigEndian(buffer);
        string type = Encoding.ASCII.GetString(buffer[4..8]);
        int headerSize = 8;
        if (size == 1)
        {
            if (left < 16 || stream.ReadAtLeast(buffer[8..16], 8, throwOnEndOfStream: false) < 8)
            {
                return null;
            }

            size = BinaryPrimitives.ReadInt64BigEndian(buffer[8..]);
            headerSize = 16;
        }
        else if (size == 0)
        {
            size = left;
        }

        return size < headerSize ? null : (size, type, headerSize);
    }

    /// <summary>The sample count of the first video track in a <c>moov</c> box's body, or null.</summary>
    private static long? VideoSamples(ReadOnlySpan<byte> moov)
    {
        foreach ((string type, int start, int length) in Children(moov))
        {
            if (type != "trak")
            {
                continue;
            }

            ReadOnlySpan<byte> trak = moov.Slice(start, length);
            if (Child(trak, "mdia") is not (int mdiaStart, int mdiaLength))
            {
                continue;
            }

            ReadOnlySpan<byte> mdia = trak.Slice(mdiaStart, mdiaLength);

            // hdlr: version and flags (4), pre_defined (4), handler_type (4).
            if (Child(mdia, "hdlr") is not (int hdlrStart, int hdlrLength) || hdlrLength < 12 || !mdia.Slice(hdlrStart + 8, 4).SequenceEqual("vide"u8))
            {
                continue;
            }

            if (Child(mdia, "minf") is (int minfStart, int minfLength)
                && Child(mdia.Slice(minfStart, minfLength), "stbl") is (int stblStart, int stblLength))
            {
                ReadOnlySpan<byte> stbl = mdia.Slice(minfStart, minfLength).Slice(stblStart, stblLength);

                // stsz: version and flags (4), sample_size (4), sample_count (4); stz2: version and flags, reserved
                // and field size (4), sample_count (4).
                if ((Child(stbl, "stsz") ?? Child(stbl, "stz2")) is (int szStart, int szLength) && szLength >= 12)
                {
                    return BinaryPrimitives.ReadUInt32BigEndian(stbl.Slice(szStart + 8, 4));
                }
            }
        }

        return null;
    }

    private static (int Start, int Length)? Child(ReadOnlySpan<byte> body, string wanted)
    {
        foreach ((string type, int start, int length) in Children(body))
        {
            if (type == wanted)
            {
                return (start, length);
            }
        }

        return null;
    }

    /// <summary>The boxes in a box's body: type, and where its own body lies. A malformed box ends the list.</summary>
    private static System.Collections.Generic.List<(string Type, int Start, int Length)> Children(ReadOnlySpan<byte> body)
    {
        var children = new System.Collections.Generic.List<(string, int, int)>();
        int at = 0;
        while (body.Length - at >= 8)
        {
            long size = BinaryPrimitives.ReadUInt32BigEndian(body[at..]);
            int headerSize = 8;
            if (size == 1 && body.Length - at >= 16)
            {
                size = BinaryPrimitives.ReadInt64BigEndian(body[(at + 8)..]);
                headerSize = 16;
            }
            else if (size == 0)
            {
                size = body.Length - at;
            }

            if (size < headerSize || size > body.Length - at)
            {
                break;
            }

            children.Add((Encoding.ASCII.GetString(body.Slice(at + 4, 4)), at + headerSize, (int)size - headerSize));
            at += (int)size;
        }

        return children;
    }
}
