using System;
using System.IO;
using System.Text;

namespace GraviRayTrace.Cli;

/// <summary>Entry point of <c>graviray</c>.</summary>
public static class Program
{
    /// <summary>Runs the command line.</summary>
    /// <param name="args">Arguments.</param>
    /// <returns>0 on success, 2 on bad input, 1 on an unexpected failure.</returns>
    public static int Main(string[] args)
    {
        // Console.Out flushes on every line; a batch prints one line per ray, so buffer and flush at the end.
        using var output = new StreamWriter(Console.OpenStandardOutput(), new UTF8Encoding(false), 1 << 16) { AutoFlush = false };
        GravirayCli.Interactive = !Console.IsOutputRedirected && !Console.IsErrorRedirected;
        try
        {
            return GravirayCli.Run(args, output, Console.Error);
        }
        finally
        {
            output.Flush();
        }
    }
}
