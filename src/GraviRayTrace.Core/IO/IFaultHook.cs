namespace GraviRayTrace.IO;

/// <summary>
/// Where a test may break the claim and update protocol: called at each named step and before each file write.
/// The library never decides to fail by itself; a host (the CLI, from an environment variable it reads) injects a
/// hook that kills the process at a step, or fails writes as a full disk would. Steps: locked, read, temp-written,
/// written, claimed, rendered, png-written, finished; settling (a read under the lock found the file mid-save and
/// waits for it).
/// </summary>
public interface IFaultHook
{
    /// <summary>The protocol reached a step.</summary>
    /// <param name="point">The step's name.</param>
    void Reached(string point);

    /// <summary>A file is about to be written (may throw the IOException a full disk gives).</summary>
    /// <param name="path">The file.</param>
    void BeforeWrite(string path);

    /// <summary>A file is about to be read (may throw the IOException a failing disk or share gives).</summary>
    /// <param name="path">The file.</param>
    void BeforeRead(string path);
}

/// <summary>The hook that does nothing: production.</summary>
public sealed class NoFaults : IFaultHook
{
    /// <summary>Gets the instance.</summary>
    public static NoFaults Instance { get; } = new();

    /// <inheritdoc />
    public void Reached(string point)
    {
    }

    /// <inheritdoc />
    public void BeforeWrite(string path)
    {
    }

    /// <inheritdoc />
    public void BeforeRead(string path)
    {
    }
}
