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
