using System;
using System.IO;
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
        SceneGenerators.Register(new ThrowingGenerator(name));
        RenderJob job = Compile(name + "\nout\n32 24\n25\nLow\n0 1\n");
        var e = Assert.Throws<ControlFileException>(() => job.ValidateFrames([3]));
        Assert.Contains($":1: the scene generator {name} failed for frame 3: InvalidOperationException: no scene for 3", e.Message, StringComparison.Ordinal);
        var none = Assert.Throws<ControlFileException>(() => job.ValidateFrames([4]));
        Assert.Contains("gave no scene for frame 4", none.Message, StringComparison.Ordinal);
    }

    private RenderJob Compile(string text)
    {
        string path = Path.Combine(_folder, "c.control");
        return RenderJob.Compile(ControlFile.Parse(text, path), path);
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
