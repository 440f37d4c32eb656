using System;
using System.IO;
using System.Text;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Jobs;

/// <summary>Files as Windows PCs of a farm write them: byte-order marks, UTF-16, Windows-1252, backslashes.</summary>
public sealed class WindowsFilesTests : IDisposable
{
    private const string Scene = "{ \"description\": \"caf\u00e9\", \"keyframes\": [ { \"time\": 0, \"distance\": 30 }, { \"time\": 2, \"distance\": 40 } ] }";

    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-windows-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Write(string name, byte[] bytes)
    {
        string path = Path.Combine(_folder, name);
        Directory.CreateDirectory(Path.GetDirectoryName(path)!);
        File.WriteAllBytes(path, bytes);
        return path;
    }

    [Theory]
    [InlineData("utf-8")]
    [InlineData("utf-8 with BOM")]
    [InlineData("utf-16le with BOM")]
    [InlineData("utf-16be with BOM")]
    public void ASceneFileInAnyUnicodeFormWindowsWritesReadsTheSame(string form)
    {
        byte[] bytes = form switch
        {
            "utf-8" => new UTF8Encoding(false).GetBytes(Scene),
            "utf-8 with BOM" => [.. new UTF8Encoding(true).GetPreamble(), .. Encoding.UTF8.GetBytes(Scene)],
            "utf-16le with BOM" => [.. Encoding.Unicode.GetPreamble(), .. Encoding.Unicode.GetBytes(Scene)],
            _ => [.. Encoding.BigEndianUnicode.GetPreamble(), .. Encoding.BigEndianUnicode.GetBytes(Scene)],
        };
        SceneFile file = SceneFile.Load(Write("s.json", bytes));
        Assert.Equal("caf\u00e9", file.Description);
        Assert.Equal(51, file.FrameCount(25));
    }

    [Fact]
    public void ASceneFileThatIsNotUnicodeIsNamedWithItsLineAndWhatToDo()
    {
        byte[] cp1252 = Encoding.Latin1.GetBytes("{\n  \"description\": \"caf\u00e9\",\n  \"keyframes\": [ { \"time\": 0 } ] }");
        var e = Assert.Throws<ControlFileException>(() => SceneFile.Load(Write("w.json", cp1252)));
        Assert.Contains("w.json:2: not UTF-8 (byte 0xE9", e.Message, StringComparison.Ordinal);
        Assert.Contains("save the scene file as UTF-8", e.Message, StringComparison.Ordinal);

        byte[] unmarked = Encoding.Unicode.GetBytes(Scene);
        var u = Assert.Throws<ControlFileException>(() => SceneFile.Load(Write("u.json", unmarked)));
        Assert.Contains("is UTF-16", u.Message, StringComparison.Ordinal);

        var lone = Assert.Throws<ControlFileException>(() => SceneFile.Load(Write("l.json", Encoding.UTF8.GetBytes("{ \"description\": \"\\ud800\", \"keyframes\": [ { \"time\": 0 } ] }"))));
        Assert.Contains("surrogate", lone.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AUtf16ControlFileIsRefusedWholeBeforeAnyLineCounts()
    {
        string path = Write("c.control", [.. Encoding.Unicode.GetPreamble(), .. Encoding.Unicode.GetBytes("DefaultPath\r\nframes\r\n8 6\r\n25\r\nLow\r\n0 1\r\n")]);
        byte[] before = File.ReadAllBytes(path);
        var e = Assert.Throws<ControlFileException>(() => new ControlStore(path).Read());
        Assert.Contains("is UTF-16", e.Message, StringComparison.Ordinal);
        Assert.Contains("Set-Content -Encoding utf8", e.Message, StringComparison.Ordinal);
        Assert.Equal(before, File.ReadAllBytes(path));
    }

    [Fact]
    public void BackslashesOfAWindowsPcNameTheSameFoldersOnEveryWorker()
    {
        Write(Path.Combine("scenes", "orbit.json"), [.. new UTF8Encoding(true).GetPreamble(), .. Encoding.UTF8.GetBytes(Scene)]);
        string path = Write("c.control", Encoding.UTF8.GetBytes("Keyframes scenes\\orbit.json\r\nout\\draft\r\n8 6\r\n25\r\nLow\r\ndiscTexture=tex\\disc.png\r\n0 1\r\n"));
        RenderJob job = RenderJob.Read(new ControlStore(path));
        Assert.Equal(Path.Combine(_folder, "out", "draft"), job.OutputFolder);
        Assert.Equal(Path.Combine(_folder, "scenes", "orbit.json"), job.GeneratorFile);
        Assert.Equal(Path.Combine(_folder, "tex", "disc.png"), job.BaseScene.DiscTexture);
        Assert.Equal("Keyframes orbit.json", job.Generator.Name);
    }

    [Fact]
    public void LineOneReadsAsWrittenByHandOrByDotNet()
    {
        Write(Path.Combine("scenes", "s.json"), Encoding.UTF8.GetBytes(Scene));
        string tab = Write("t.control", Encoding.UTF8.GetBytes("Keyframes\tscenes/s.json\nframes\n8 6\n25\nLow\n0 1\n"));
        Assert.Equal("Keyframes s.json", RenderJob.Read(new ControlStore(tab)).Generator.Name);

        string qualified = Write("q.control", Encoding.UTF8.GetBytes("My.Generator, Plugin, Version=1.0.0.0, Culture=neutral\nframes\n8 6\n25\nLow\n0 1\n"));
        var e = Assert.Throws<ControlFileException>(() => RenderJob.Read(new ControlStore(qualified)));
        Assert.Contains("expected " + Path.Combine(_folder, "Plugin.dll"), e.Message, StringComparison.Ordinal);
    }


    [Fact]
    public void AWindows1252CommentKeepsItsBytesThroughAWorkersRewrite()
    {
        byte[] before = [.. Encoding.UTF8.GetBytes("DefaultPath\r\nframes\r\n8 6\r\n25\r\nLow\r\n# caf"), 0xE9, .. Encoding.UTF8.GetBytes(" \u00e9t\u00e9 \U0001F600\r\n0 1\r\n1 1\r\n")];
        string path = Write("w.control", before);
        var store = new ControlStore(path);
        store.Update(file => (file.With(1, FrameEntry.Pending with { Status = FrameStatus.Finished }), 0));
        byte[] after = File.ReadAllBytes(path);
        Assert.Equal(before.Length, after.Length); // "1 1" became "1 3": same length
        Assert.Equal(before[..^5], after[..^5]); // the comment's 0xE9 (not U+FFFD), the UTF-8 and the emoji as they were
        Assert.Equal("1 3\r\n", Encoding.ASCII.GetString(after[^5..]));
    }

}
