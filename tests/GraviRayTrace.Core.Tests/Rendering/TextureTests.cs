using System;
using System.Buffers.Binary;
using System.IO;
using GraviRayTrace.Rendering;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public sealed class TextureTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-texture-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    /// <summary>A w x h texture, black but for one white texel.</summary>
    private static Texture OneTexel(int w, int h, int x, int y)
    {
        var texels = new Rgb[w * h];
        texels[(y * w) + x] = new Rgb(1, 1, 1);
        return Texture.FromLinear(w, h, texels);
    }

    [Fact]
    public void SkyIsLookedUpByDirection()
    {
        // x = (phi / 2 pi) w, y = (theta / pi) h, texel centres at i + 1/2.
        Texture sky = OneTexel(8, 4, 3, 1);
        Assert.Equal(1, sky.Sky((1.5 / 4) * Math.PI, (3.5 / 8) * 2 * Math.PI).R, 1e-12);
        Assert.Equal(1, sky.Sky((1.5 / 4) * Math.PI, ((3.5 / 8) * 2 * Math.PI) + (4 * Math.PI)).R, 1e-12); // wraps in phi
        Assert.Equal(1, sky.Sky((1.5 / 4) * Math.PI, ((3.5 / 8) * 2 * Math.PI) - (2 * Math.PI)).R, 1e-12);
        Assert.Equal(0.5, sky.Sky((1.5 / 4) * Math.PI, (4.0 / 8) * 2 * Math.PI).R, 1e-12); // bilinear, half way
        Assert.Equal(0, sky.Sky((3.5 / 4) * Math.PI, (3.5 / 8) * 2 * Math.PI).R, 1e-12);
    }

    [Fact]
    public void DiscIsLookedUpByRadiusAndAzimuth()
    {
        // y = (r - r_in) / (r_out - r_in) h: the second of four rows covers r in [r_in + d, r_in + 2d].
        Texture disc = OneTexel(4, 4, 0, 1);
        double inner = 6, outer = 20, d = (outer - inner) / 4;
        Assert.Equal(1, disc.Disc(inner + (1.5 * d), (0.5 / 4) * 2 * Math.PI, inner, outer).R, 1e-12);
        Assert.Equal(0, disc.Disc(inner + (3.5 * d), (0.5 / 4) * 2 * Math.PI, inner, outer).R, 1e-12);
    }

    [Fact]
    public void TexturesRoundTripThroughPng()
    {
        Texture original = TextureGenerators.Disc(64, 16);
        string path = Path.Combine(_folder, "disc.png");
        original.SavePng(path);
        Texture loaded = Texture.Load(path);
        Assert.Equal(64, loaded.Width);
        Assert.Equal(16, loaded.Height);
        for (int y = 0; y < 16; y++)
        {
            for (int x = 0; x < 64; x++)
            {
                Assert.Equal(original.Texel(x, y), loaded.Texel(x, y));
            }
        }
    }

    [Fact]
    public void GeneratorsAreDeterministic()
    {
        Texture a = TextureGenerators.Disc(32, 8), b = TextureGenerators.Disc(32, 8);
        var stars = new[] { new Star(10, 20, 1, 0.6), new Star(-170, -80, 5, 1.5) };
        Texture s1 = TextureGenerators.Sky(stars, 64), s2 = TextureGenerators.Sky(stars, 64);
        for (int y = 0; y < 8; y++)
        {
            for (int x = 0; x < 32; x++)
            {
                Assert.Equal(a.Texel(x, y), b.Texel(x, y));
                Assert.Equal(s1.Texel(x, y), s2.Texel(x, y));
            }
        }

        // The first star (RA 10, dec 20) lands at x = 10/360 w, y = 70/180 h.
        Rgb brightest = s1.Texel((int)(10 / 360.0 * 64), (int)(70 / 180.0 * 32));
        Assert.True(brightest.G > 0.1);
    }

    [Fact]
    public void AMissingTextureIsAClearError()
    {
        string path = Path.Combine(_folder, "none.png");
        TextureException e = Assert.Throws<TextureException>(() => Texture.Load(path));
        Assert.Contains(path, e.Message);
    }

    [Fact]
    public void ACorruptTextureIsAClearError()
    {
        string path = Path.Combine(_folder, "corrupt.png");
        File.WriteAllBytes(path, [0x89, (byte)'P', (byte)'N', (byte)'G', 1, 2, 3, 4, 5, 6, 7, 8, 9]);
        TextureException e = Assert.Throws<TextureException>(() => Texture.Load(path));
        Assert.Contains(path, e.Message);
    }

    [Fact]
    public void AnOversizedTextureIsRejectedFromItsHeaderBeforeDecoding()
    {
        // A PNG whose header claims 30000 x 30000 pixels and that holds no image data at all: decoding would fail
        // (or need 2.7 GB); the size check must come first.
        string path = Path.Combine(_folder, "huge.png");
        using (var stream = File.Create(path))
        {
            stream.Write([0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A]);
            byte[] ihdr = new byte[13];
            BinaryPrimitives.WriteInt32BigEndian(ihdr, 30000);
            BinaryPrimitives.WriteInt32BigEndian(ihdr.AsSpan(4), 30000);
            ihdr[8] = 8;
            ihdr[9] = 2;
            WriteChunk(stream, "IHDR", ihdr);
            WriteChunk(stream, "IEND", []);
        }

        TextureException e = Assert.Throws<TextureException>(() => Texture.Load(path));
        Assert.Contains("too large", e.Message);
        Assert.Contains("30000 x 30000", e.Message);
    }

    /// <summary>A whole 16 x 8 grey RGB PNG, built chunk by chunk so that parts of it can be spoiled.</summary>
    private static byte[] Png(int headerWidth = 16, byte[]? idat = null)
    {
        byte[] rows = new byte[8 * (1 + (3 * 16))];
        for (int y = 0; y < 8; y++)
        {
            rows.AsSpan((y * 49) + 1, 48).Fill(0x80);
        }

        var compressed = new MemoryStream();
        using (var z = new System.IO.Compression.ZLibStream(compressed, System.IO.Compression.CompressionLevel.Optimal, leaveOpen: true))
        {
            z.Write(rows);
        }

        var png = new MemoryStream();
        png.Write([0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A]);
        byte[] ihdr = new byte[13];
        BinaryPrimitives.WriteInt32BigEndian(ihdr, headerWidth);
        BinaryPrimitives.WriteInt32BigEndian(ihdr.AsSpan(4), 8);
        ihdr[8] = 8;
        ihdr[9] = 2;
        WriteChunk(png, "IHDR", ihdr);
        WriteChunk(png, "IDAT", idat ?? compressed.ToArray());
        WriteChunk(png, "IEND", []);
        return png.ToArray();
    }

    [Fact]
    public void AWholePngLoads()
    {
        string path = Path.Combine(_folder, "good.png");
        File.WriteAllBytes(path, Png());
        Texture texture = Texture.Load(path);
        Assert.Equal((16, 8), (texture.Width, texture.Height));
        Assert.Equal(Srgb.ToLinear(0x80), texture.Texel(15, 7).R);
    }

    public static TheoryData<string, string> CorruptFiles => new()
    {
        { "truncated", "truncated PNG" },
        { "bad-zlib", "corrupt image" },
        { "width-0", "corrupt image" },
        { "gif", "not a PNG or JPEG" },
        { "truncated-jpeg", "truncated JPEG" },
        { "empty", "not a PNG or JPEG" },
    };

    [Theory]
    [MemberData(nameof(CorruptFiles))]
    public void EveryCorruptTextureIsAClearErrorNotACrashOrAHalfBlackSky(string kind, string message)
    {
        byte[] good = Png();
        byte[] bytes = kind switch
        {
            "truncated" => good[..(good.Length / 2)],
            "bad-zlib" => Png(idat: [0x78, 0x9C, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF]),
            "width-0" => Png(headerWidth: 0),

            // A 940-byte GIF may declare 65535 x 65535 frames; only PNG and JPEG are decoded at all.
            "gif" => [.. "GIF89a"u8, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, (byte)';'],
            "truncated-jpeg" => [0xFF, 0xD8, 0xFF, 0xE0, 0, 16, .. "JFIF"u8, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 0xFF, 0xDA, 0, 8, 1, 2, 3],
            _ => [],
        };
        string path = Path.Combine(_folder, kind + ".img");
        File.WriteAllBytes(path, bytes);
        TextureException e = Assert.Throws<TextureException>(() => Texture.Load(path));
        Assert.Contains(message, e.Message);
        Assert.Contains(path, e.Message);
    }

    [Fact]
    public void LinksThatLeadNowhereAreMissingTexturesAndAFifoIsRefused()
    {
        string dangling = Path.Combine(_folder, "dangling.png");
        File.CreateSymbolicLink(dangling, Path.Combine(_folder, "nothing.png"));
        string loop = Path.Combine(_folder, "loop.png");
        File.CreateSymbolicLink(loop, loop);
        string fifo = GraviRayTrace.Tests.IO.FileKindTests.MakeFifo(Path.Combine(_folder, "fifo.png"));
        Assert.Contains("not found", Assert.Throws<TextureException>(() => Texture.Load(dangling)).Message);
        Assert.Contains("not found", Assert.Throws<TextureException>(() => Texture.Load(loop)).Message);
        Assert.Contains("FIFO", Assert.Throws<TextureException>(() => Texture.Load(fifo)).Message);
        Assert.Contains("empty", Assert.Throws<TextureException>(() => Texture.Load(string.Empty)).Message);
    }

    private static void WriteChunk(Stream stream, string type, byte[] data)
    {
        byte[] length = new byte[4];
        BinaryPrimitives.WriteInt32BigEndian(length, data.Length);
        stream.Write(length);
        byte[] typed = new byte[4 + data.Length];
        System.Text.Encoding.ASCII.GetBytes(type).CopyTo(typed, 0);
        data.CopyTo(typed, 4);
        stream.Write(typed);
        byte[] crc = new byte[4];
        BinaryPrimitives.WriteUInt32BigEndian(crc, Crc32(typed));
        stream.Write(crc);
    }

    private static uint Crc32(byte[] data)
    {
        uint crc = 0xFFFFFFFF;
        foreach (byte b in data)
        {
            crc ^= b;
            for (int k = 0; k < 8; k++)
            {
                crc = (crc & 1) != 0 ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
            }
        }

        return ~crc;
    }
}
