using System;
using System.IO;
using System.Text;
using System.Threading;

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
        var terminal = new Terminal(!Console.IsOutputRedirected && !Console.IsErrorRedirected);

        // Code graviray loads (a scene generator's assembly) may end the process with Environment.Exit, even with 0,
        // in the middle of a command: the command did not finish, so the process must not report success.
        bool finished = false;
        AppDomain.CurrentDomain.ProcessExit += (_, _) =>
        {
            if (!Volatile.Read(ref finished))
            {
                Console.Error.WriteLine($"error: the process was ended (Environment.Exit({Environment.ExitCode})) before the command finished: by a scene generator's code? Whatever it was doing is not done; exit code {GravirayCli.ExitFailure}");
                Environment.ExitCode = GravirayCli.ExitFailure;
            }
        };
        try
        {
            int code = GravirayCli.Run(args, output, Console.Error, terminal);
            Volatile.Write(ref finished, true);
            return code;
        }
        finally
        {
            Volatile.Write(ref finished, true);
            output.Flush();
        }
    }
}
