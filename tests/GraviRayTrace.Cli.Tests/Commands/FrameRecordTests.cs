using System;
using System.IO;
using System.Linq;
using GraviRayTrace.Rendering;
using GraviRayTrace.Tests;
using SixLabors.ImageSharp;
using SixLabors.ImageSharp.PixelFormats;
using Xunit;

namespace GraviRayTrace.Cli.Tests.Commands;

/// <summary>Every PNG records how it was made, and <c>still --from-png</c> makes it again, to the byte.</summary>
public sealed class FrameRecordTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-record-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void AWorkersFrameRecordsItsSettingsAndRendersAgainToTheByte()
    {
        // A texture named relative to the control file: the record keeps it relative, so every PC writes the same bytes.
        File.Copy(Path.Combine(Repository.Root, "textures", "disc.png"), Path.Combine(_folder, "my-disc.png"));
        string control = Path.Combine(_folder, "c.control");
        File.WriteAllText(control, "DefaultPath\nframes\n40 30\n25\nHigh\nspin=0.5\ndiscTexture=my-disc.png\n4400 1\n");
        CliRun render = CliRunner.Run("render", control);
        Assert.True(render.ExitCode == 0, render.Error);
        string frame = Path.Combine(_folder, "frames", "frame04400.png");

        FrameRecord record = FrameRecord.Read(frame)!;
        Assert.StartsWith("graviray ", record["Software"]);
        Assert.Equal("4400", record[FrameRecord.FrameKeyword]);
        Assert.Equal("c.control", record[FrameRecord.ControlKeyword]);
        string settings = record[FrameRecord.SettingsKeyword]!;
        Assert.Contains("spin=0.5\n", settings);
        Assert.Contains("quality=High\n", settings);
        Assert.Contains("discTexture=my-disc.png\n", settings);
        Assert.Contains("tolerance=auto\n", settings);
        Assert.True(double.Parse(record[FrameRecord.ToleranceKeyword]!, System.Globalization.CultureInfo.InvariantCulture) > 0);
        Assert.DoesNotContain(_folder, string.Join("\n", record.Entries.Select(e => e.Value)));

        // From another working folder: the texture is found beside the control file named in the record.
        string again = Path.Combine(_folder, "again.png");
        string cwd = Directory.GetCurrentDirectory();
        CliRun still = CliRunner.Run("still", "--from-png", frame, "-o", again);
        Assert.True(still.ExitCode == 0, still.Error);
        Assert.Equal(cwd, Directory.GetCurrentDirectory());
        Assert.Equal(File.ReadAllBytes(frame), File.ReadAllBytes(again));
    }

    [Fact]
    public void AStillRecordsItsOptionsToo()
    {
        string first = Path.Combine(_folder, "a.png"), second = Path.Combine(_folder, "b.png");
        Assert.Equal(0, CliRunner.Run("still", "--width", "24", "--height", "18", "--inclination", "85", "--effects", "disc,redshift", "-o", first).ExitCode);
        CliRun again = CliRunner.Run("still", "--from-png", first, "-o", second);
        Assert.True(again.ExitCode == 0, again.Error);
        Assert.Equal(File.ReadAllBytes(first), File.ReadAllBytes(second));
        Assert.Contains("effects=disc,redshift\n", FrameRecord.Read(first)![FrameRecord.SettingsKeyword]);
    }

    [Fact]
    public void APngWithoutARecordOrWithOptionsIsRefused()
    {
        string plain = Path.Combine(_folder, "plain.png");
        using (var image = new Image<Rgb24>(4, 4))
        {
            image.SaveAsPng(plain);
        }

        CliRun none = CliRunner.Run("still", "--from-png", plain, "-o", Path.Combine(_folder, "x.png"));
        Assert.Equal(2, none.ExitCode);
        Assert.Contains("records no settings", none.Error);

        string made = Path.Combine(_folder, "made.png");
        Assert.Equal(0, CliRunner.Run("still", "--width", "8", "--height", "6", "-o", made).ExitCode);
        CliRun mixed = CliRunner.Run("still", "--from-png", made, "--spin", "0.2", "-o", Path.Combine(_folder, "y.png"));
        Assert.Equal(2, mixed.ExitCode);
        Assert.Contains("do not give --spin", mixed.Error);
        CliRun over = CliRunner.Run("still", "--from-png", made, "-o", made);
        Assert.Equal(2, over.ExitCode);
        Assert.Contains("is the PNG it re-renders", over.Error);
    }
}
