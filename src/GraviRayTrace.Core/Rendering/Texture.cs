using System;
using System.IO;
using SixLabors.ImageSharp;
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

    /// <summary>Loads a PNG, JPEG or other image ImageSharp reads, after checking its size from the header.</summary>
    /// <param name="path">The file.</param>
    /// <returns>The texture.</returns>
    /// <exception cref="TextureException">Missing, unreadable, corrupt or oversized file.</exception>
    public static Texture Load(string path)
    {
        if (!File.Exists(path))
        {
            throw new TextureException($"texture not found: {path}");
        }

        try
        {
            IImageInfo? info = Image.Identify(path);
            if (info is null)
            {
                throw new TextureException($"not an image ImageSharp can read: {path}");
            }

            if ((long)info.Width * info.Height > MaxPixels)
            {
                throw new TextureException($"texture too large: {path} is {info.Width} x {info.Height}, more than {MaxPixels} pixels");
            }

            using Image<Rgb24> image = Image.Load<Rgb24>(path);
            byte[] bytes = new byte[3L * image.Width * image.Height];
            image.CopyPixelDataTo(bytes);
            return new Texture(image.Width, image.Height, bytes);
        }
        catch (UnknownImageFormatException e)
        {
            throw new TextureException($"not an image ImageSharp can read: {path} ({e.Message})", e);
        }
        catch (InvalidImageContentException e)
        {
            throw new TextureException($"corrupt image: {path} ({e.Message})", e);
        }
        catch (ImageFormatException e)
        {
            throw new TextureException($"corrupt image: {path} ({e.Message})", e);
        }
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
