using System;

namespace GraviRayTrace.Cli;

/// <summary>Entry point of <c>graviray</c>.</summary>
public static class Program
{
    /// <summary>Runs the command line.</summary>
    /// <param name="args">Arguments.</param>
    /// <returns>0 on success, 2 on bad input, 1 on an unexpected failure.</returns>
    public static int Main(string[] args) => GravirayCli.Run(args, Console.Out, Console.Error);
}
