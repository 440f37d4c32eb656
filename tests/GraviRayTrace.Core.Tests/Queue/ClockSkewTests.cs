using System;
using System.IO;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

public sealed class ClockSkewTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-clock-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void AClockThatIsOffFromTheFileServersIsMeasuredAndWarnedOf()
    {
        // The local file system stamps with the real clock: one a minute ahead of it reads as a minute off.
        TimeSpan ahead = ClockSkew.Measure(_folder, () => DateTimeOffset.UtcNow.AddSeconds(60))!.Value;
        Assert.InRange(ahead.TotalSeconds, -61, -58);
        Assert.Contains("60 s ahead of the file server's", ClockSkew.Warning(ahead));
        TimeSpan behind = ClockSkew.Measure(_folder, () => DateTimeOffset.UtcNow.AddSeconds(-30))!.Value;
        Assert.Contains("behind", ClockSkew.Warning(behind));

        TimeSpan same = ClockSkew.Measure(_folder)!.Value;
        Assert.True(same.Duration() < TimeSpan.FromSeconds(2), same.ToString());
        Assert.Null(ClockSkew.Warning(same));
        Assert.Empty(Directory.GetFileSystemEntries(_folder)); // the probe is gone
        Assert.Null(ClockSkew.Measure(Path.Combine(_folder, "missing")));
    }
}
