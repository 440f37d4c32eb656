using System;
using System.IO;
using GraviRayTrace.Queue;
using Xunit;

namespace GraviRayTrace.Tests.Queue;

public sealed class OwnerFileLockTests : IDisposable
{
    private readonly string _folder = Directory.CreateTempSubdirectory("graviray-owner-").FullName;

    public void Dispose() => Directory.Delete(_folder, recursive: true);

    private string Owner => Path.Combine(_folder, "film.control.lock.owner");

    [Fact]
    public void OneHolderAtATimeAndTheReleaseFreesIt()
    {
        using (OwnerFileLock? first = OwnerFileLock.TryTake(Owner, "a"))
        {
            Assert.NotNull(first);
            Assert.StartsWith("a ", File.ReadAllText(Owner));
            Assert.Null(OwnerFileLock.TryTake(Owner, "b"));
        }

        Assert.False(File.Exists(Owner));
        using OwnerFileLock? second = OwnerFileLock.TryTake(Owner, "b");
        Assert.NotNull(second);
    }

    [Fact]
    public void ADeadHoldersLockIsTakenOverOnlyAfterItsExpiry()
    {
        File.WriteAllText(Owner, $"dead {DateTime.UtcNow.AddSeconds(20):yyyy-MM-dd'T'HH:mm:ss.fff'Z'} {Guid.NewGuid():N}");
        Assert.Null(OwnerFileLock.TryTake(Owner, "b")); // not yet expired
        Assert.True(File.Exists(Owner));

        File.WriteAllText(Owner, $"dead {DateTime.UtcNow.AddSeconds(-1):yyyy-MM-dd'T'HH:mm:ss.fff'Z'} {Guid.NewGuid():N}");
        Assert.Null(OwnerFileLock.TryTake(Owner, "b")); // this try removes the stale file ...
        using OwnerFileLock? taken = OwnerFileLock.TryTake(Owner, "b"); // ... and the next takes it
        Assert.NotNull(taken);
        Assert.Single(Directory.GetFiles(_folder));
    }

    [Fact]
    public void AnEmptyOwnerFileIsABeingWrittenLockUntilItIsOld()
    {
        File.WriteAllText(Owner, string.Empty);
        Assert.Null(OwnerFileLock.TryTake(Owner, "b"));
        Assert.True(File.Exists(Owner));
        File.SetLastWriteTimeUtc(Owner, DateTime.UtcNow - OwnerFileLock.Hold - TimeSpan.FromSeconds(1));
        Assert.Null(OwnerFileLock.TryTake(Owner, "b"));
        Assert.False(File.Exists(Owner));
    }

    [Fact]
    public void AReleaseAfterATakeOverLeavesTheNewHoldersFile()
    {
        OwnerFileLock? old = OwnerFileLock.TryTake(Owner, "a");
        Assert.NotNull(old);
        string theirs = $"b {DateTime.UtcNow.AddSeconds(30):yyyy-MM-dd'T'HH:mm:ss.fff'Z'} {Guid.NewGuid():N}";
        File.WriteAllText(Owner, theirs); // as if b took it over after a's expiry
        old.Dispose();
        Assert.Equal(theirs, File.ReadAllText(Owner));
    }
}
