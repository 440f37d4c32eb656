using System;
using System.IO;
using System.Linq;
using GraviRayTrace.IO;
using Xunit;

namespace GraviRayTrace.Tests.IO;

public sealed class AtomicFileTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-atomic-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    [Fact]
    public void AbandonedTemporariesAreRemovedByHolderAndAgeAndLiveOnesKept()
    {
        string host = AtomicFile.HostAndInstance; // host~instance: this host's name and process table
        string name = string.Concat(Environment.MachineName.Select(c => char.IsAsciiLetterOrDigit(c) || c is '-' or '_' ? c : '_'));
        Assert.StartsWith(name + "~", host, StringComparison.Ordinal);
        string guid = new('a', 32);
        string deadHere = Touch($".film.control.{host}~{int.MaxValue - 7}.{guid}.tmp");

        // The same host name in another process table (a container with host networking, a PC cloned from one image):
        // its pid says nothing here, so its file is left until it is old.
        string sameNameElsewhere = Touch($".film.control.{name}~00000000~{int.MaxValue - 7}.{guid}.tmp");
        string deadProbe = Touch($".graviray-clock.{host}~{int.MaxValue - 7}.{guid}.tmp");
        string liveHere = Touch($".film.control.{host}~{Environment.ProcessId}.{guid}.tmp");
        string freshElsewhere = Touch($".frame00001.png.other-pc~17.{guid}.tmp");
        string oldElsewhere = Touch($".frame00002.png.other-pc~17.{guid}.tmp");
        File.SetLastWriteTimeUtc(oldElsewhere, DateTime.UtcNow - AtomicFile.StaleAge - TimeSpan.FromMinutes(1));
        string notOurs = Touch(".notes.tmp");

        string[] removed = AtomicFile.RemoveStale(_folder).Select(Path.GetFileName).Order().ToArray()!;

        Assert.Equal(new[] { Path.GetFileName(deadHere), Path.GetFileName(oldElsewhere), Path.GetFileName(deadProbe) }.Order(), removed);
        Assert.True(File.Exists(sameNameElsewhere));
        Assert.True(File.Exists(liveHere));
        Assert.True(File.Exists(freshElsewhere));
        Assert.True(File.Exists(notOurs));
    }

    [Fact]
    public void AWriteLeavesNoTemporaryAndNamesItsHolder()
    {
        string target = Path.Combine(_folder, "x.txt");
        AtomicFile.WriteAllText(target, "hello");
        Assert.Equal("hello", File.ReadAllText(target));
        Assert.Equal(new[] { "x.txt" }, Directory.GetFiles(_folder).Select(Path.GetFileName));

        // A write that fails half-way removes its temporary too.
        Assert.Throws<InvalidOperationException>(() => AtomicFile.Write(target, _ => throw new InvalidOperationException()));
        Assert.Equal(new[] { "x.txt" }, Directory.GetFiles(_folder).Select(Path.GetFileName));
    }

    [Fact]
    [System.Runtime.Versioning.UnsupportedOSPlatform("windows")] // owner and mode are Unix notions
    public void AReplaceKeepsTheFilesModeAndAsFarAsItMayItsOwner()
    {
        string target = Path.Combine(_folder, "film.control");
        File.WriteAllText(target, "old");
        File.SetUnixFileMode(target, UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.GroupRead | UnixFileMode.GroupWrite | UnixFileMode.OtherRead);
        (uint User, uint Group) mine = FileKinds.Owner(target)!.Value;

        // Root (as in CI) may give the file to another user, as the share's owner would have it; anyone else may not,
        // and the file then becomes the writer's.
        bool given = FileKinds.TrySetOwner(target, (4242, 4343));
        AtomicFile.WriteAllText(target, "new");

        Assert.Equal("new", File.ReadAllText(target));
        Assert.Equal(given ? (4242u, 4343u) : mine, FileKinds.Owner(target));
        Assert.Equal(UnixFileMode.UserRead | UnixFileMode.UserWrite | UnixFileMode.GroupRead | UnixFileMode.GroupWrite | UnixFileMode.OtherRead, File.GetUnixFileMode(target));
    }

    private string Touch(string name)
    {
        string path = Path.Combine(_folder, name);
        File.WriteAllText(path, "partial");
        return path;
    }
}
