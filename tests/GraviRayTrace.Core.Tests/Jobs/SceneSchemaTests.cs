using System.IO;
using System.Linq;
using System.Text.Json;
using GraviRayTrace.Jobs;
using Xunit;

namespace GraviRayTrace.Tests.Jobs;

/// <summary>The scene files' JSON Schema: made from the parameter table, shipped as a file, and true to what the program reads.</summary>
public sealed class SceneSchemaTests
{
    private static string Shipped => Path.Combine(Repository.Root, "controls", "scene.schema.json");

    [Fact]
    public void TheShippedSchemaIsTheOneTheProgramMakes()
    {
        string made = SceneSchema.Text();
        Assert.True(File.ReadAllText(Shipped).ReplaceLineEndings("\n") == made, "controls/scene.schema.json is out of date: run graviray scene schema -o controls/scene.schema.json");
    }

    [Fact]
    public void TheKeyListsAreTheParameterTables()
    {
        // The scene-file keys are the table's ParameterUse.SceneFile entries; the camera keys a generator's path sets
        // by default (Scenes cannot read the table, which lies above it) are its ParameterUse.Path entries.
        Assert.Equal(
            GraviRayTrace.Rendering.Parameters.All.Where(p => (p.Use & GraviRayTrace.Rendering.ParameterUse.Path) != 0).Select(p => p.Key).Order(),
            GraviRayTrace.Scenes.SceneGenerators.CameraKeys.Order());
        Assert.Equal(["distance", "inclination", "viewAngle", "cameraTilt", "cameraYaw", "cameraAperture", "fov", "framing", "spin", "discInner", "discOuter", "counterRotating", "effects", "discTemperature", "tolerance"], SceneFile.Keys.Select(p => p.Key));
    }

    [Fact]
    public void EveryKeyAKeyframeMayGiveIsInTheSchemaAndNoOther()
    {
        using var schema = JsonDocument.Parse(SceneSchema.Text());
        JsonElement keyframe = schema.RootElement.GetProperty("properties").GetProperty("keyframes").GetProperty("items").GetProperty("properties");
        string[] named = keyframe.EnumerateObject().Select(p => p.Name).Order().ToArray();
        Assert.Equal(SceneFile.Keys.Select(p => p.Key).Append("time").Append("frame").Order(), named);
    }

    [Fact]
    public void TheShippedScenesUseOnlyWhatTheSchemaAllowsAndStillLoad()
    {
        using var schema = JsonDocument.Parse(SceneSchema.Text());
        JsonElement root = schema.RootElement.GetProperty("properties");
        JsonElement keyframe = root.GetProperty("keyframes").GetProperty("items").GetProperty("properties");
        foreach (string file in Directory.GetFiles(Path.Combine(Repository.Root, "controls", "scenes"), "*.json").Where(f => !f.EndsWith("schema.json", System.StringComparison.Ordinal)))
        {
            using var scene = JsonDocument.Parse(File.ReadAllText(file), new JsonDocumentOptions { CommentHandling = JsonCommentHandling.Skip, AllowTrailingCommas = true });
            Assert.All(scene.RootElement.EnumerateObject(), p => Assert.True(root.TryGetProperty(p.Name, out _), $"{file}: {p.Name}"));
            foreach (JsonElement frame in scene.RootElement.GetProperty("keyframes").EnumerateArray())
            {
                Assert.All(frame.EnumerateObject(), p => Assert.True(keyframe.TryGetProperty(p.Name, out _), $"{file}: {p.Name}"));
            }

            Assert.True(SceneFile.Load(file).FrameCount(25) > 0);
        }
    }
}
