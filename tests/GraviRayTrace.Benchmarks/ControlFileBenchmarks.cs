using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Text;
using BenchmarkDotNet.Attributes;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Benchmarks;

/// <summary>
/// Every control-file operation on a file of 100,000 frames, the bound the README states: a reset of all of
/// them once held the lock for about 50 s (it was quadratic). Each must stay linear: compare the two sizes.
/// </summary>
[MemoryDiagnoser]
public class ControlFileBenchmarks : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-bench-control-").FullName;
    private string _text = string.Empty;
    private ControlFile _file = null!;
    private ControlStore _store = null!;

    [Params(10_000, 100_000)]
    public int Frames { get; set; }

    [GlobalSetup]
    public void Setup()
    {
        var text = new StringBuilder("DefaultPath\r\nframes\r\n1600 1200\r\n25\r\nHigh\r\n# a comment\r\n");
        for (int f = 0; f < Frames; f++)
        {
            text.Append(f).Append(f % 3 == 0 ? " 3\r\n" : " 1\r\n");
        }

        _text = text.ToString();
        _file = ControlFile.Parse(_text, "bench.control");
        string path = Path.Combine(_folder, "bench.control");
        File.WriteAllText(path, _text);
        _store = new ControlStore(path);
    }

    public void Dispose()
    {
        Directory.Delete(_folder, recursive: true);
        GC.SuppressFinalize(this);
    }

    [Benchmark]
    public int Parse() => ControlFile.Parse(_text, "bench.control").Frames.Count;

    [Benchmark]
    public int Format() => _file.With(Frames / 2, new FrameEntry(FrameStatus.Processing, "w", DateTimeOffset.UnixEpoch)).Format().Length;

    /// <summary>control reset --frames 0-N: one copy, however many frames change.</summary>
    [Benchmark]
    public int ResetAll() => _file.WithFrames(_file.Frames.Keys.Select(f => new KeyValuePair<int, FrameEntry>(f, FrameEntry.Pending))).Format().Length;

    /// <summary>A whole claim as a worker makes it on disk: lock, read, change one line, write, rename, unlock.</summary>
    [Benchmark]
    public int ClaimOnDisk() => _store.Update(f =>
    {
        int frame = f.Frames.First(e => e.Value.Status == FrameStatus.Pending).Key;
        return (f.With(frame, new FrameEntry(FrameStatus.Pending)), frame);
    });
}
