namespace GraviRayTrace.Cli;

/// <summary>
/// Where a run's output goes, decided once by <see cref="Program"/> and passed to the commands that draw live
/// progress (not a process-wide setting: a test, or the demo's nested runs, pass their own).
/// </summary>
/// <param name="Interactive">Standard output and error are a terminal: live progress bars, not log lines.</param>
public sealed record Terminal(bool Interactive)
{
    /// <summary>Gets the terminal of a redirected run (a log, a test): plain lines.</summary>
    public static Terminal Redirected { get; } = new(false);
}
