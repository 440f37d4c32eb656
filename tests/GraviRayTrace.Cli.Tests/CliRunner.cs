using System.IO;

namespace GraviRayTrace.Cli.Tests;

internal sealed record CliRun(int ExitCode, string Output, string Error);

internal static class CliRunner
{
    public static CliRun Run(params string[] args)
    {
        var output = new StringWriter();
        var error = new StringWriter();
        int code = GravirayCli.Run(args, output, error);
        return new CliRun(code, output.ToString(), error.ToString());
    }

    /// <summary>Runs with standard output as bytes, as Program gives it: for "-o -".</summary>
    public static (CliRun Run, byte[] Output) RunBinary(params string[] args)
    {
        var bytes = new MemoryStream();
        var output = new StreamWriter(bytes);
        var error = new StringWriter();
        int code = GravirayCli.Run(args, output, error);
        output.Flush();
        return (new CliRun(code, string.Empty, error.ToString()), bytes.ToArray());
    }
}
