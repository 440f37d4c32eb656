using System;
using System.Globalization;
using System.Text;

namespace GraviRayTrace.IO;

/// <summary>
/// Text files as Windows PCs write them, made the UTF-8 graviray reads: a UTF-8 byte-order mark (Windows PowerShell
/// 5.1, Visual Studio, older Notepad) is dropped, UTF-16 with a byte-order mark (PowerShell 5.1's <c>&gt;</c>) is
/// converted, and anything else that is not UTF-8 (a Windows-1252 "café", UTF-16 without a mark) is refused with
/// the line and what to do.
/// </summary>
public static class TextFiles
{
    private static readonly UTF8Encoding s_strict = new(encoderShouldEmitUTF8Identifier: false, throwOnInvalidBytes: true);

    /// <summary>The file's bytes as UTF-8 without a byte-order mark.</summary>
    /// <param name="bytes">The bytes as read.</param>
    /// <param name="path">The file, for messages.</param>
    /// <param name="what">What the file is ("scene file"), for messages.</param>
    /// <returns>UTF-8 bytes.</returns>
    /// <exception cref="FileProblemException">The bytes are not UTF-8 or UTF-16 text (its Path is "file:line" where the
    /// line is known).</exception>
    public static byte[] ToUtf8(byte[] bytes, string path, string what)
    {
        ArgumentNullException.ThrowIfNull(bytes);
        if (bytes.AsSpan().StartsWith((ReadOnlySpan<byte>)[0xEF, 0xBB, 0xBF]))
        {
            bytes = bytes[3..];
        }
        else if (bytes.Length >= 2 && ((bytes[0] == 0xFF && bytes[1] == 0xFE) || (bytes[0] == 0xFE && bytes[1] == 0xFF)))
        {
            Encoding utf16 = bytes[0] == 0xFF ? new UnicodeEncoding(false, true, true) : new UnicodeEncoding(true, true, true);
            try
            {
                return s_strict.GetBytes(utf16.GetString(bytes, 2, bytes.Length - 2));
            }
            catch (Exception e) when (e is DecoderFallbackException or EncoderFallbackException or ArgumentException)
            {
                throw new FileProblemException($"{path}: a UTF-16 {what} that is not whole UTF-16 text; save it as UTF-8", e);
            }
        }

        if (Utf16Problem(bytes) is string utf16Problem)
        {
            throw new FileProblemException(path, utf16Problem);
        }

        try
        {
            s_strict.GetCharCount(bytes);
        }
        catch (DecoderFallbackException e)
        {
            int at = Math.Clamp(e.Index, 0, bytes.Length - 1);
            int line = 1;
            for (int i = 0; i < at; i++)
            {
                line += bytes[i] == (byte)'\n' ? 1 : 0;
            }

            throw new FileProblemException(string.Create(CultureInfo.InvariantCulture, $"{path}:{line}"),
                string.Create(CultureInfo.InvariantCulture, $"not UTF-8 (byte 0x{bytes[at]:X2}, as Windows-1252 or Latin-1 write 'é' and the like): save the {what} as UTF-8 (Notepad: Save as, Encoding UTF-8; PowerShell: Set-Content -Encoding utf8)"));
        }

        return bytes;
    }

    /// <summary>The first of 256 code points (Unicode's last private-use plane) that stand for bytes that are not UTF-8.</summary>
    private const int ByteEscape = 0x10FF00;

    /// <summary>
    /// Decodes UTF-8 so that it encodes back to the same bytes: a byte that is not part of valid UTF-8 (a Windows-1252
    /// 'é' in a comment) becomes a code point of its own, U+10FF00 plus the byte, which <see cref="EncodeKeepingBytes"/>
    /// turns back into that byte. A file written by a worker then keeps every byte of the lines it did not change.
    /// </summary>
    /// <param name="bytes">The bytes.</param>
    /// <returns>The text.</returns>
    public static string DecodeKeepingBytes(byte[] bytes)
    {
        ArgumentNullException.ThrowIfNull(bytes);
        try
        {
            return s_strict.GetString(bytes);
        }
        catch (DecoderFallbackException)
        {
            var text = new StringBuilder(bytes.Length);
            ReadOnlySpan<byte> left = bytes;
            while (!left.IsEmpty)
            {
                if (Rune.DecodeFromUtf8(left, out Rune rune, out int used) == System.Buffers.OperationStatus.Done)
                {
                    text.Append(rune.ToString());
                    left = left[used..];
                }
                else
                {
                    text.Append(char.ConvertFromUtf32(ByteEscape + left[0]));
                    left = left[1..];
                }
            }

            return text.ToString();
        }
    }

    /// <summary>Encodes text as UTF-8, turning the code points <see cref="DecodeKeepingBytes"/> made for bytes back into them.</summary>
    /// <param name="text">The text.</param>
    /// <returns>The bytes.</returns>
    public static byte[] EncodeKeepingBytes(string text)
    {
        ArgumentNullException.ThrowIfNull(text);
        if (!text.Contains('\uDBFF', StringComparison.Ordinal))
        {
            return Encoding.UTF8.GetBytes(text); // U+10FF00-U+10FFFF all start with the high surrogate U+DBFF
        }

        var bytes = new System.Collections.Generic.List<byte>(text.Length + 16);
        Span<byte> buffer = stackalloc byte[4];
        foreach (Rune rune in text.EnumerateRunes())
        {
            if (rune.Value >= ByteEscape)
            {
                bytes.Add((byte)(rune.Value - ByteEscape));
            }
            else
            {
                int n = rune.EncodeToUtf8(buffer);
                for (int i = 0; i < n; i++)
                {
                    bytes.Add(buffer[i]);
                }
            }
        }

        return [.. bytes];
    }

    /// <summary>
    /// Why bytes look like UTF-16 without a byte-order mark (NUL bytes, which no text file of graviray's holds), or
    /// null; for a control file too, which workers rewrite and so must stay UTF-8.
    /// </summary>
    /// <param name="bytes">The bytes.</param>
    /// <returns>The message, or null.</returns>
    public static string? Utf16Problem(ReadOnlySpan<byte> bytes)
    {
        bool marked = bytes.Length >= 2 && ((bytes[0] == 0xFF && bytes[1] == 0xFE) || (bytes[0] == 0xFE && bytes[1] == 0xFF));
        return marked || bytes[..Math.Min(bytes.Length, 4096)].Contains((byte)0)
            ? "is UTF-16 (as Windows PowerShell 5.1's > and Out-File write), or holds NUL bytes; graviray reads UTF-8, with or without a byte-order mark: save it as UTF-8 (PowerShell: Get-Content FILE | Set-Content -Encoding utf8 NEW; Notepad: Save as, Encoding UTF-8)"
            : null;
    }
}
