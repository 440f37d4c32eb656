using System;
using System.IO;
using System.Linq;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>A film's settings are fixed when its frames are claimed: changed through control set, never by drift.</summary>
public sealed class SettingsDriftTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-drift-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Control => Path.Combine(_folder, "e.control");

    private ControlFile Read() => ControlFile.Parse(File.ReadAllText(Control), Control);

    private void Init() => Assert.Equal(0, CliRunner.Run("control", "init", Control, "--generator", "Fixed", "--set", "viewAngleRate=20", "--set", "effects=sky,disc", "--width", "24", "--height", "18", "--quality", "Low", "--frames", "0-9").ExitCode);

    /// <summary>An edit as editors and sed -i make it: a new file renamed over the old one.</summary>
    private void EditByHand(string from, string to)
    {
        File.WriteAllText(Control + ".new", File.ReadAllText(Control).Replace(from, to, StringComparison.Ordinal));
        File.Move(Control + ".new", Control, overwrite: true);
    }

    [Fact]
    public void AHandEditAfterFramesWereMadeIsRefusedUntilAcceptedAndEveryFrameThenMatchesStill()
    {
        Init();
        Assert.Equal(0, CliRunner.Run("render", Control, "--frames", "0-4").ExitCode);
        EditByHand("effects=sky,disc\n", "effects=disc\n");

        // A worker starting now would mix two looks in one film: it stops with what to do, and the edit stays.
        CliRun refused = CliRunner.Run("render", Control);
        Assert.Equal(2, refused.ExitCode);
        Assert.Contains("edited by hand since control set wrote them", refused.Error);
        Assert.Contains("5 finished frames were made with other settings", refused.Error);
        Assert.Contains("effects=disc\n", File.ReadAllText(Control));
        Assert.Equal(5, Read().Frames.Values.Count(f => f.Status == FrameStatus.Pending));

        CliRun status = CliRunner.Run("control", "status", Control, "--json");
        using (var json = System.Text.Json.JsonDocument.Parse(status.Output))
        {
            Assert.Equal(5, json.RootElement.GetProperty("outdated").GetInt32());
            Assert.True(json.RootElement.GetProperty("editedByHand").GetBoolean());
        }

        CliRun accept = CliRunner.Run("control", "set", Control);
        Assert.True(accept.ExitCode == 0, accept.Error);
        Assert.Contains("5 finished frames were made with other settings", accept.Output);
        Assert.Contains("5 frames returned to pending", CliRunner.Run("control", "reset", Control, "--outdated").Output);
        CliRun render = CliRunner.Run("render", Control);
        Assert.True(render.ExitCode == 0, render.Error);

        foreach (int frame in Enumerable.Range(0, 10))
        {
            string still = Path.Combine(_folder, "still.png");
            Assert.Equal(0, CliRunner.Run("still", "--control", Control, "--frame", frame.ToString(System.Globalization.CultureInfo.InvariantCulture), "-o", still).ExitCode);
            Assert.Equal(File.ReadAllBytes(still), File.ReadAllBytes(Path.Combine(_folder, "frames", $"frame{frame:D5}.png")));
        }
    }

    [Fact]
    public void ControlSetChecksTheWholeSceneListsOutdatedFramesAndRequeuesOnRequest()
    {
        Init();
        Assert.Equal(0, CliRunner.Run("render", Control, "--frames", "0-2").ExitCode);
        byte[] before = File.ReadAllBytes(Control);

        CliRun bad = CliRunner.Run("control", "set", Control, "discInner=30", "discOuter=20");
        Assert.Equal(2, bad.ExitCode);
        Assert.Contains("discInner", bad.Error);
        CliRun misspelt = CliRunner.Run("control", "set", Control, "discOutr=15");
        Assert.Equal(2, misspelt.ExitCode);
        Assert.Contains("did you mean 'discOuter'", misspelt.Error);
        Assert.Equal(before, File.ReadAllBytes(Control));

        CliRun set = CliRunner.Run("control", "set", Control, "spin=0.5", "effects=");
        Assert.True(set.ExitCode == 0, set.Error);
        Assert.Contains("spin=0.5, effects removed", set.Output);
        Assert.Contains("3 finished frames were made with other settings", set.Output);
        string text = File.ReadAllText(Control);
        Assert.Contains("spin=0.5\n", text);
        Assert.DoesNotContain("effects=", text);

        CliRun requeue = CliRunner.Run("control", "set", Control, "spin=0.6", "--requeue");
        Assert.True(requeue.ExitCode == 0, requeue.Error);
        Assert.Contains("3 finished frames made with other settings returned to pending", requeue.Output);
        Assert.All(Read().Frames.Values, f => Assert.Equal(FrameStatus.Pending, f.Status));
    }

    [Fact]
    public void FinishedLinesRecordTheSettingsTheyWereMadeWith()
    {
        Init();
        Assert.Equal(0, CliRunner.Run("render", Control, "--frames", "3").ExitCode);
        string fingerprint = Read().Settings.Single(s => s.Key == "fingerprint").Value;
        Assert.Equal(fingerprint, Read().Frames[3].Version);
        Assert.Matches(@"\n3 3 \S+ \S+Z [0-9.]+s " + fingerprint + @"\n", File.ReadAllText(Control));
    }

    [Fact]
    public void StatusListsTheWorkers()
    {
        File.WriteAllText(Control, "DefaultPath\nframes\n8 6\n25\nLow\n0 3 pc-1:7 2026-12-20T10:00:00.000Z 2s\n1 3 pc-1:7 2026-12-20T10:00:05.000Z 4s\n2 2 pc-2:9 2099-01-01T00:00:00.000Z\n3 1\n");
        CliRun run = CliRunner.Run("control", "status", Control, "--workers");
        Assert.Contains("  pc-1:7: 2 frames finished, 3.00 s a frame, holds nothing, last finished 2026-12-20T10:00:05Z", run.Output);
        Assert.Contains("  pc-2:9: 0 frames finished, -, holds 1 frame (live, lease until 2099-01-01T00:00:00Z), none finished", run.Output);
    }


    [Theory]
    [InlineData("control status")]
    [InlineData("render")]
    [InlineData("path --no-sheet")]
    public void AMissingTextureIsNamedByFileLineAndKeyBeforeAnyWork(string command)
    {
        File.WriteAllText(Control, "DefaultPath\nframes\n8 6\n25\nLow\nskyTexture=textures/nosuch.png\n0 1\n");
        byte[] before = File.ReadAllBytes(Control);
        CliRun run = CliRunner.Run([.. command.Split(' ').Take(command.StartsWith("path", StringComparison.Ordinal) ? 1 : command.Split(' ').Length), Control, .. command.StartsWith("path", StringComparison.Ordinal) ? ["--no-sheet"] : Array.Empty<string>()]);
        Assert.Equal(2, run.ExitCode);
        Assert.Contains($"{Control}:6: skyTexture: {Path.Combine(_folder, "textures", "nosuch.png")} not found", run.Error);
        Assert.Equal(before, File.ReadAllBytes(Control));
        Assert.False(Directory.Exists(Path.Combine(_folder, "frames")));
    }


    [Fact]
    public void ASceneFileEditedByHandAfterFramesWereMadeIsNoticedToo()
    {
        string scene = Path.Combine(_folder, "orbit.json");
        File.Copy(Path.Combine(GraviRayTrace.Tests.Repository.Root, "controls", "scenes", "orbit.json"), scene);
        Assert.Equal(0, CliRunner.Run("control", "init", Control, "--generator", "Keyframes orbit.json", "--width", "24", "--height", "18", "--quality", "Low", "--frames", "0-3").ExitCode);
        Assert.Equal(0, CliRunner.Run("render", Control, "--frames", "0-1").ExitCode);
        File.WriteAllText(scene + ".new", File.ReadAllText(scene).Replace("\"distance\": 30", "\"distance\": 31", StringComparison.Ordinal));
        File.Move(scene + ".new", scene, overwrite: true);

        CliRun refused = CliRunner.Run("render", Control);
        Assert.Equal(2, refused.ExitCode);
        Assert.Contains("its settings or scene file were edited by hand", refused.Error);
        Assert.Contains("2 finished frames were made with other settings", refused.Error);
    }

}
