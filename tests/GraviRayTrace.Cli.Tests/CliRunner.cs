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
}
