using System;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Scenes;
using Xunit;

namespace GraviRayTrace.Tests.Jobs;

public sealed class GeneratorLineTests : IDisposable
{
    private const string SampleLine = "GraviRayTrace.Samples.RisingOrbitGenerator, GraviRayTrace.SampleGenerator";
    private readonly string _folder = Path.Combine(Path.GetTempPath(), "graviray-generator-" + Guid.NewGuid().ToString("N"));

    public GeneratorLineTests() => Directory.CreateDirectory(_folder);

    public void Dispose()
    {
        try
        {
            Directory.Delete(_folder, recursive: true);
        }
        catch (UnauthorizedAccessException)
        {
            // Windows keeps a loaded assembly's file open for the life of the process.
        }
    }

    [Fact]
    public void ASampleGeneratorLoadsFromBesideTheControlFile()
    {
        // Not referenced by this test assembly: only the copy beside the control file can provide the type.
        Assert.DoesNotContain(typeof(GeneratorLineTests).Assembly.GetReferencedAssemblies(), a => a.Name == "GraviRayTrace.SampleGenerator");
        File.Copy(Path.Combine(AppContext.BaseDirectory, "SampleGenerator", "GraviRayTrace.SampleGenerator.dll"), Path.Combine(_folder, "GraviRayTrace.SampleGenerator.dll"));
        RenderJob job = Compile(SampleLine + "\nout\n32 24\n25\nLow\nspin=0.5\n0 1\n");
        Assert.Equal("RisingOrbit", job.Generator.Name);
        Assert.Equal(601, job.Generator.FrameCount(25));
        (SceneDescription first, _) = job.Frame(0);
        (SceneDescription last, _) = job.Frame(600);
        Assert.Equal(30, first.ViewDistance);
        Assert.Equal(60, first.ViewInclination);
        Assert.Equal(96, last.ViewInclination);
        Assert.Equal(0.5, last.Spin);

        // Loaded into a context of its own, which shares graviray's library.
        Type type = job.Generator.GetType();
        Assert.Equal(Path.Combine(_folder, "GraviRayTrace.SampleGenerator.dll"), type.Assembly.Location);
        Assert.NotEqual(System.Runtime.Loader.AssemblyLoadContext.Default, System.Runtime.Loader.AssemblyLoadContext.GetLoadContext(type.Assembly));
        Assert.Same(typeof(ISceneGenerator).Assembly, System.Runtime.Loader.AssemblyLoadContext.GetLoadContext(type.Assembly)!.LoadFromAssemblyName(typeof(ISceneGenerator).Assembly.GetName()));
    }

    [Fact]
    public void AMissingAssemblyOrTypeIsAClearError()
    {
        var missing = Assert.Throws<ControlFileException>(() => Compile(SampleLine + "\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains(":1: scene generator assembly 'GraviRayTrace.SampleGenerator' not found: expected " + Path.Combine(_folder, "GraviRayTrace.SampleGenerator.dll"), missing.Message, StringComparison.Ordinal);

        File.Copy(Path.Combine(AppContext.BaseDirectory, "SampleGenerator", "GraviRayTrace.SampleGenerator.dll"), Path.Combine(_folder, "GraviRayTrace.SampleGenerator.dll"));
        var type = Assert.Throws<ControlFileException>(() => Compile("GraviRayTrace.Samples.Nope, GraviRayTrace.SampleGenerator\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains("type 'GraviRayTrace.Samples.Nope' not found", type.Message, StringComparison.Ordinal);
        Assert.Contains("its generators: GraviRayTrace.Samples.RisingOrbitGenerator", type.Message, StringComparison.Ordinal);

        File.WriteAllText(Path.Combine(_folder, "Broken.dll"), "not an assembly");
        var broken = Assert.Throws<ControlFileException>(() => Compile("A.B, Broken\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains("cannot be loaded as a .NET assembly", broken.Message, StringComparison.Ordinal);

        var escape = Assert.Throws<ControlFileException>(() => Compile("A.B, ../elsewhere/Evil\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains("plain assembly name", escape.Message, StringComparison.Ordinal);

        var unknown = Assert.Throws<ControlFileException>(() => Compile("Spiral\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains("unknown scene generator 'Spiral' (known: DefaultPath, Fixed", unknown.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AGeneratorThatThrowsIsAnErrorOfLineOneNotACrash()
    {
        string name = "Throwing" + Guid.NewGuid().ToString("N");
        RenderJob job = Compile(name + "\nout\n32 24\n25\nLow\n0 1\n", SceneGenerators.BuiltIn.With(new ThrowingGenerator(name)));
        var e = Assert.Throws<ControlFileException>(() => job.ValidateFrames([3]));
        Assert.Contains($":1: the scene generator {name} failed for frame 3: InvalidOperationException: no scene for 3", e.Message, StringComparison.Ordinal);
        var none = Assert.Throws<ControlFileException>(() => job.ValidateFrames([4]));
        Assert.Contains("gave no scene for frame 4", none.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AGeneratorThatFailsOnlyAtRenderTimeFailsTheFrameNotTheFarm()
    {
        // Valid when the worker checked every frame, failing when the frame is rendered (a file of its own gone, say).
        string name = "Flaky" + Guid.NewGuid().ToString("N");
        var flaky = new FlakyGenerator(name);
        string path = Path.Combine(_folder, "c.control");
        File.WriteAllText(path, name + "\nout\n8 6\n25\nLow\n0 1\n1 1\n");
        RenderJob job = RenderJob.Read(new ControlStore(path), generators: SceneGenerators.BuiltIn.With(flaky));
        job.ValidateFrames([0, 1]);
        flaky.Broken = true;
        var processor = new FrameRenderProcessor(job, 1, _ => (null, null), NoFaults.Instance);
        var e = Assert.Throws<FrameRenderException>(() => processor.Process(1, new AlwaysHeld(), System.Threading.CancellationToken.None));
        Assert.Contains("IOException: the path file went away", e.Message, StringComparison.Ordinal);

        // The worker counts it against the frame and goes on with the others: no exception leaves Run.
        var worker = new FrameWorker(new ControlStore(path), new WorkerOptions("w", TimeSpan.FromMinutes(1), MaxFailures: 1), new SilentLog());
        Assert.Empty(worker.Run(processor, System.Threading.CancellationToken.None));
        ControlFile after = ControlFile.Parse(File.ReadAllText(path), path);
        Assert.All(after.Frames.Values, f => Assert.Equal(FrameStatus.Failed, f.Status));
        Assert.Contains("the path file went away", after.Frames[1].Reason, StringComparison.Ordinal);
    }

    [Fact]
    public void ARunningWorkerTakesUpControlSetAndStopsAtAHandEdit()
    {
        string path = Path.Combine(_folder, "f.control");
        File.WriteAllText(path, "DefaultPath\nout\n8 6\n25\nLow\nspin=0.5\n0 1\n");
        var store = new ControlStore(path);
        var processor = new FrameRenderProcessor(RenderJob.Read(store), 1, _ => (null, null), NoFaults.Instance);
        Assert.Null(((IFrameProcessor)processor).Prepare(store.Read())); // unchanged

        // As control set does it: the settings and the fingerprint they now have, together.
        ControlFile set = store.Read().WithSettings([new("spin", "0.6")], path);
        set = set.WithSettings([new(RenderJob.FingerprintKey, RenderJob.FingerprintOf(set, path))], path);
        Assert.Contains("changed by control set", ((IFrameProcessor)processor).Prepare(set), StringComparison.Ordinal);
        Assert.Equal(0.6, processor.Job.BaseScene.Spin);

        // By hand: the settings change, the fingerprint line does not.
        ControlFile edited = set.WithSettings([new("spin", "0.7")], path);
        var e = Assert.Throws<ControlFileException>(() => ((IFrameProcessor)processor).Prepare(edited));
        Assert.Contains("not through control set", e.Message, StringComparison.Ordinal);
        Assert.Equal(0.6, processor.Job.BaseScene.Spin);
    }

    [Fact]
    public void AGeneratorWithNoPathKeysIsAnErrorOfLineOneNotACrash()
    {
        string name = "Keyless" + Guid.NewGuid().ToString("N");
        var e = Assert.Throws<ControlFileException>(() => Compile(name + "\nout\n32 24\n25\nLow\nspin=0.5\n0 1\n", SceneGenerators.BuiltIn.With(new KeylessGenerator(name))));
        Assert.Contains(":1: the scene generator " + name + " gives no PathKeys (null)", e.Message, StringComparison.Ordinal);
    }

    private sealed class KeylessGenerator(string name) : ISceneGenerator
    {
        public string Name => name;

        public System.Collections.Generic.IReadOnlyList<string> Aliases => [];

        public System.Collections.Generic.IReadOnlyCollection<string> PathKeys => null!;

        public int FrameCount(double fps) => 10;

        public SceneDescription Frame(SceneDescription baseScene, int frame, double fps) => baseScene;
    }

    [Fact]
    public void AGeneratorThatHangsIsGivenUpAtTheTimeLimitAndStopsAtOnceWhenTheWorkerIs()
    {
        string name = "Hanging" + Guid.NewGuid().ToString("N");
        var hanging = new FlakyGenerator(name);
        string path = Path.Combine(_folder, "h.control");
        File.WriteAllText(path, name + "\nout\n8 6\n25\nLow\n0 1\n");
        RenderJob job = RenderJob.Read(new ControlStore(path), generators: SceneGenerators.BuiltIn.With(hanging));
        job.ValidateFrames([0]);
        hanging.Hang = true;
        var processor = new FrameRenderProcessor(job, 1, _ => (null, null), NoFaults.Instance) { TimeLimit = TimeSpan.FromMilliseconds(300) };

        var watch = System.Diagnostics.Stopwatch.StartNew();
        var e = Assert.Throws<FrameRenderException>(() => processor.Process(0, new AlwaysHeld(), System.Threading.CancellationToken.None));
        Assert.Contains("gave no scene for frame 0 within the frame time limit", e.Message, StringComparison.Ordinal);
        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(20));

        // SIGTERM (the worker's token) is obeyed within moments, whatever the generator does.
        processor.TimeLimit = System.Threading.Timeout.InfiniteTimeSpan;
        using var stop = new System.Threading.CancellationTokenSource(TimeSpan.FromMilliseconds(200));
        watch.Restart();
        Assert.ThrowsAny<OperationCanceledException>(() => processor.Process(0, new AlwaysHeld(), stop.Token));
        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(20));
        hanging.Hang = false;
    }

    [Fact]
    public void ARenderLongerThanTheTimeLimitFailsThatFrame()
    {
        string path = Path.Combine(_folder, "slow.control");
        File.WriteAllText(path, "DefaultPath\nout\n640 480\n25\nUltraHigh\neffects=none\n0 1\n");
        var processor = new FrameRenderProcessor(RenderJob.Read(new ControlStore(path)), 1, _ => (null, null), NoFaults.Instance) { TimeLimit = TimeSpan.FromMilliseconds(50) };
        var e = Assert.Throws<FrameRenderException>(() => processor.Process(0, new AlwaysHeld(), System.Threading.CancellationToken.None));
        Assert.Contains("took longer than the frame time limit", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AGeneratorWhoseStaticConstructorThrowsIsAnErrorOfLineOne()
    {
        // This test assembly, copied beside the control file, is the generator's assembly: its type below throws as it
        // is first touched, as a plugin's static constructor might.
        string dll = typeof(GeneratorLineTests).Assembly.Location;
        File.Copy(dll, Path.Combine(_folder, "StaticThrows.dll"));
        var e = Assert.Throws<ControlFileException>(() => Compile(typeof(StaticThrowsGenerator).FullName + ", StaticThrows\nout\n32 24\n25\nLow\n0 1\n"));
        Assert.Contains(":1: the static constructor of 'GraviRayTrace.Tests.Jobs.StaticThrowsGenerator' threw: a plugin's static constructor failed", e.Message, StringComparison.Ordinal);
    }

    private RenderJob Compile(string text, SceneGenerators? generators = null)
    {
        string path = Path.Combine(_folder, "c.control");
        return RenderJob.Compile(ControlFile.Parse(text, path), path, generators: generators);
    }

    private sealed class AlwaysHeld : IFrameClaim
    {
        public bool CommitWhileHeld(Action commit)
        {
            commit();
            return true;
        }
    }

    private sealed class SilentLog : IWorkerLog
    {
        public void Claimed(int frame, int remaining, int total)
        {
        }

        public void Finished(int frame, string summary)
        {
        }

        public void Info(string message)
        {
        }
    }

    private sealed class FlakyGenerator(string name) : ISceneGenerator
    {
        public bool Broken { get; set; }

        public volatile bool Hang;

        public string Name => name;

        public System.Collections.Generic.IReadOnlyList<string> Aliases => [];

        public int FrameCount(double fps) => 10;

        public SceneDescription Frame(SceneDescription baseScene, int frame, double fps)
        {
            while (Hang)
            {
                System.Threading.Thread.Sleep(10); // as a generator stuck on a share that does not answer
            }

            return Broken ? throw new IOException("the path file went away") : baseScene;
        }
    }

    private sealed class ThrowingGenerator(string name) : ISceneGenerator
    {
        public string Name => name;

        public System.Collections.Generic.IReadOnlyList<string> Aliases => [];

        public int FrameCount(double fps) => 10;

        public SceneDescription Frame(SceneDescription baseScene, int frame, double fps) =>
            frame == 4 ? null! : throw new InvalidOperationException("no scene for " + frame);
    }
}

/// <summary>A generator whose static constructor throws (loaded by the test above from a copy of this assembly).</summary>
public sealed class StaticThrowsGenerator : ISceneGenerator
{
    // An explicit static constructor, so that it runs before the first instance is made (not lazily, as a field
    // initializer's may).
    static StaticThrowsGenerator() => throw new InvalidOperationException("a plugin's static constructor failed");

    public string Name => "StaticThrows";

    public System.Collections.Generic.IReadOnlyList<string> Aliases => [];

    public int FrameCount(double fps) => 1;

    public SceneDescription Frame(SceneDescription baseScene, int frame, double fps) => baseScene;
}
