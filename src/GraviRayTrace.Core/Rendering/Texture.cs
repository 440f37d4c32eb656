using System;
using System.IO;
using GraviRayTrace.IO;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.Formats.Jpeg;
using SixLabors.ImageSharp.Formats.Png;
using SixLabors.ImageSharp.Memory;
using SixLabors.ImageSharp.PixelFormats;

namespace GraviRayTrace.Rendering;

/// <summary>A texture in linear light with bilinear filtering, and the 2015 program's sky and disc mappings.</summary>
/// <remarks>
/// Sky (equirectangular, by the asymptotic direction): x = (phi / 2pi) w mod w, y = (theta / pi) h.
/// Disc (by the hit): x = (phi / 2pi) w mod w, y = (r - r_in) / (r_out - r_in) h. Texel centres are at i + 1/2;
/// x wraps round, y is clamped.
/// </remarks>
public sealed class Texture
{
    /// <summary>The most pixels a texture file may have (checked from its header, before decoding).</summary>
    public const long MaxPixels = 64L * 1024 * 1024;

    // 8-bit sRGB, three bytes a texel, decoded through a table on sampling: a 4096 x 2048 sky is 25 MB, not 200.
    private readonly byte[] _srgb;

    /// <summary>Creates a texture from 8-bit sRGB texels (R, G, B bytes), row by row from the top.</summary>
    /// <param name="width">Width.</param>
    /// <param name="height">Height.</param>
    /// <param name="srgb">3 * width * height bytes.</param>
    public Texture(int width, int height, byte[] srgb)
    {
        ArgumentNullException.ThrowIfNull(srgb);
        if (width < 1 || height < 1 || srgb.Length != 3L * width * height)
        {
            throw new ArgumentException("srgb must hold 3 * width * height bytes", nameof(srgb));
        }

        Width = width;
        Height = height;
        _srgb = srgb;
    }

    /// <summary>Creates a texture from linear colours (quantised to 8-bit sRGB).</summary>
    /// <param name="width">Width.</param>
    /// <param name="height">Height.</param>
    /// <param name="texels">width * height colours.</param>
    /// <returns>The texture.</returns>
    public static Texture FromLinear(int width, int height, Rgb[] texels)
    {
        ArgumentNullException.ThrowIfNull(texels);
        byte[] bytes = new byte[3 * texels.Length];
        for (int i = 0; i < texels.Length; i++)
        {
            bytes[3 * i] = Srgb.ToCode(texels[i].R);
            bytes[(3 * i) + 1] = Srgb.ToCode(texels[i].G);
            bytes[(3 * i) + 2] = Srgb.ToCode(texels[i].B);
        }

        return new Texture(width, height, bytes);
    }

    /// <summary>Writes the texture as PNG (atomically).</summary>
    /// <param name="path">The target.</param>
    public void SavePng(string path)
    {
        using Image<Rgb24> image = Image.LoadPixelData<Rgb24>(_srgb, Width, Height);
        IO.AtomicFile.Write(path, stream => image.SaveAsPng(stream));
    }

    /// <summary>Gets the width in texels.</summary>
    public int Width { get; }

    /// <summary>Gets the height in texels.</summary>
    public int Height { get; }

    /// <summary>The most bytes a texture file may hold: read in full before decoding.</summary>
    public const long MaxFileBytes = 256L << 20;

    /// <summary>
    /// The most memory ImageSharp may take for any one buffer while decoding a texture: a 64-megapixel RGBA image
    /// fits (256 MiB), a decompression bomb does not.
    /// </summary>
    public const int MaxDecodeMegabytes = 320;

    /// <summary>
    /// Gets the decoding every image read from a share uses: PNG and JPEG only (a GIF or TIFF decodes every frame,
    /// and a tiny file can ask for gigabytes), within <see cref="MaxDecodeMegabytes"/> per buffer.
    /// </summary>
    public static Configuration Decoding { get; } = new(new PngConfigurationModule(), new JpegConfigurationModule())
    {
        MemoryAllocator = MemoryAllocator.Create(new MemoryAllocatorOptions { AllocationLimitMegabytes = MaxDecodeMegabytes }),
    };

    /// <summary>
    /// Loads a PNG or JPEG texture: a regular file (through any links) of at most <see cref="MaxFileBytes"/>,
    /// whole (a PNG's chunks run to IEND, a JPEG's data to its end marker), of at most <see cref="MaxPixels"/>
    /// by its header, decoded within <see cref="MaxDecodeMegabytes"/> per buffer. Only the first image of a
    /// file is read.
    /// </summary>
    /// <param name="path">The file.</param>
    /// <returns>The texture.</returns>
    /// <exception cref="TextureException">Missing, not a regular file, corrupt, truncated, another format or too large.</exception>
    public static Texture Load(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        if (path.Length == 0)
        {
            throw new TextureException("texture path is empty");
        }

        byte[] bytes;
        try
        {
            bytes = FileKinds.ReadBounded(path, MaxFileBytes);
        }
        catch (FileProblemException e)
        {
            throw new TextureException($"texture {e.Problem}: {path}", e);
        }
        catch (Exception e) when (e is IOException or UnauthorizedAccessException)
        {
            throw new TextureException($"texture cannot be read: {path} ({e.Message})", e);
        }

        if (WholenessProblem(bytes) is string problem)
        {
            throw new TextureException($"{problem}: {path}");
        }

        try
        {
            IImageInfo? info = Image.Identify(Decoding, new MemoryStream(bytes, writable: false));
            if (info is null)
            {
                throw new TextureException($"not a PNG or JPEG image: {path}");
            }

            if (info.Width < 1 || info.Height < 1)
            {
                throw new TextureException($"corrupt image: {path} claims {info.Width} x {info.Height} pixels");
            }

            if ((long)info.Width * info.Height > MaxPixels)
            {
                throw new TextureException($"texture too large: {path} is {info.Width} x {info.Height}, more than {MaxPixels} pixels");
            }

            using Image<Rgb24> image = Image.Load<Rgb24>(Decoding, new MemoryStream(bytes, writable: false));
            byte[] texels = new byte[3L * image.Width * image.Height];
            image.CopyPixelDataTo(texels);
            return new Texture(image.Width, image.Height, texels);
        }
        catch (TextureException)
        {
            throw;
        }
        catch (InvalidMemoryOperationException e)
        {
            throw new TextureException($"texture too large to decode within {MaxDecodeMegabytes} MiB: {path}", e);
        }
        catch (Exception e) when (e is not OutOfMemoryException)
        {
            // A decoder's failure on hostile data may be any exception (bad zlib data, an index out of range): each
            // means this file cannot be a texture, never a fault of the renderer.
            throw new TextureException($"corrupt image: {path} ({e.Message})", e);
        }
    }

    /// <summary>
    /// Why the bytes are not a whole PNG or JPEG, or null. ImageSharp 2.1 decodes a truncated file without
    /// complaint and leaves the missing rows black, so the container is checked first: a PNG's signature and
    /// chunks up to IEND, each within the file (their CRCs are checked by the decoder); a JPEG's start marker and an
    /// end-of-image marker after its first scan.
    /// </summary>
    /// <param name="bytes">The file's bytes.</param>
    /// <returns>The problem, or null.</returns>
    public static string? WholenessProblem(ReadOnlySpan<byte> bytes)
    {
        ReadOnlySpan<byte> png = [0x89, (byte)'P', (byte)'N', (byte)'G', 0x0D, 0x0A, 0x1A, 0x0A];
        if (bytes.StartsWith(png))
        {
            long at = png.Length;
            while (at + 12 <= bytes.Length)
            {
                long length = System.Buffers.Binary.BinaryPrimitives.ReadUInt32BigEndian(bytes[(int)at..]);
                ReadOnlySpan<byte> type = bytes.Slice((int)at + 4, 4);
                at += 12 + length;
                if (at > bytes.Length)
                {
                    return "truncated PNG (a chunk runs past the end of the file)";
                }

                if (type.SequenceEqual("IEND"u8))
                {
                    return null;
                }
            }

            return "truncated PNG (no IEND chunk)";
        }

        if (bytes.Length >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
        {
            ReadOnlySpan<byte> startOfScan = [0xFF, 0xDA];
            ReadOnlySpan<byte> endOfImage = [0xFF, 0xD9];
            int scan = bytes.IndexOf(startOfScan);
            return scan >= 0 && bytes[scan..].LastIndexOf(endOfImage) > 0 ? null : "truncated JPEG (no end-of-image marker after its scan)";
        }

        return "not a PNG or JPEG image";
    }

    /// <summary>Bilinear sample at texel coordinates (x wraps, y clamps).</summary>
    /// <param name="x">Horizontal position in texels.</param>
    /// <param name="y">Vertical position in texels.</param>
    /// <returns>The colour.</returns>
    public Rgb Sample(double x, double y)
    {
        double fx = x - 0.5, fy = Math.Clamp(y - 0.5, 0, Height - 1);
        double x0 = Math.Floor(fx), y0 = Math.Floor(fy);
        double tx = fx - x0, ty = fy - y0;
        int ix0 = Wrap((long)x0, Width), ix1 = Wrap((long)x0 + 1, Width);
        int iy0 = (int)y0, iy1 = Math.Min(iy0 + 1, Height - 1);
        Rgb top = (Texel(ix0, iy0) * (1 - tx)) + (Texel(ix1, iy0) * tx);
        Rgb bottom = (Texel(ix0, iy1) * (1 - tx)) + (Texel(ix1, iy1) * tx);
        return (top * (1 - ty)) + (bottom * ty);
    }

    /// <summary>One texel in linear light.</summary>
    /// <param name="x">Column.</param>
    /// <param name="y">Row.</param>
    /// <returns>The colour.</returns>
    public Rgb Texel(int x, int y)
    {
        int i = 3 * ((y * Width) + x);
        return new Rgb(Srgb.ToLinear(_srgb[i]), Srgb.ToLinear(_srgb[i + 1]), Srgb.ToLinear(_srgb[i + 2]));
    }

    /// <summary>The sky seen in the direction (theta, phi).</summary>
    /// <param name="theta">Polar angle, 0 to pi.</param>
    /// <param name="phi">Azimuth, any real.</param>
    /// <returns>The colour.</returns>
    public Rgb Sky(double theta, double phi) => Sample(phi / (2 * Math.PI) * Width, theta / Math.PI * Height);

    /// <summary>The disc at (r, phi).</summary>
    /// <param name="r">Radius within the disc.</param>
    /// <param name="phi">Azimuth.</param>
    /// <param name="inner">Disc inner radius.</param>
    /// <param name="outer">Disc outer radius.</param>
    /// <returns>The colour.</returns>
    public Rgb Disc(double r, double phi, double inner, double outer) =>
        Sample(phi / (2 * Math.PI) * Width, (r - inner) / (outer - inner) * Height);

    private static int Wrap(long i, int n)
    {
        long m = i % n;
        return (int)(m < 0 ? m + n : m);
    }
}

/// <summary>A texture that cannot be used: missing, unreadable, corrupt or too large.</summary>
public sealed class TextureException : Exception
{
    /// <summary>Creates the exception.</summary>
    public TextureException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">What is wrong, naming the file.</param>
    public TextureException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">What is wrong.</param>
    /// <param name="innerException">The cause.</param>
    public TextureException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}
