using System;
using System.Collections.Generic;
using System.CommandLine;
using System.IO;
using System.Linq;
using GraviRayTrace.Cli.Commands;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;
using GraviRayTrace.Queue;
using GraviRayTrace.Rendering;

namespace GraviRayTrace.Cli;

/// <summary>The command tree and the mapping of outcomes to exit codes.</summary>
public static class GravirayCli
{
    /// <summary>Success.</summary>
    public const int ExitOk = 0;

    /// <summary>An unexpected failure (a bug or an I/O fault).</summary>
    public const int ExitFailure = 1;

    /// <summary>Bad input: options, files or values. Nothing on disk was changed.</summary>
    public const int ExitBadInput = 2;

    /// <summary>render: the worker went on to the end, but frames it may render are marked failed (see control status).</summary>
    public const int ExitFramesFailed = 3;

    /// <summary>
    /// The byte stream under standard output, for a command that writes a file there ("-o -"): the stream under
    /// <paramref name="output"/> when it is a stream writer, as Program's is.
    /// </summary>
    /// <param name="output">The command's output writer (flushed by the caller).</param>
    /// <returns>The stream.</returns>
    /// <exception cref="UsageException">The output is text only (it cannot carry a PNG).</exception>
    public static Stream BinaryOutput(TextWriter output) => output is StreamWriter writer
        ? writer.BaseStream
        : throw new UsageException("--output: standard output here takes text only; name a file");

    /// <summary>Builds the root command with every subcommand.</summary>
    /// <param name="terminal">Where the output goes (default: redirected).</param>
    /// <returns>The root command.</returns>
    public static RootCommand BuildRoot(Terminal? terminal = null)
    {
        terminal ??= Terminal.Redirected;
        var root = new RootCommand("GraviRayTrace: renders what a rotating (Kerr) black hole with a thin accretion disc looks like.");
        root.Subcommands.Add(new TraceCommand());
        root.Subcommands.Add(new StillCommand(terminal));
        root.Subcommands.Add(new TextureCommand());
        root.Subcommands.Add(new RenderCommand(terminal));
        root.Subcommands.Add(new ControlCommand(terminal));
        root.Subcommands.Add(new BenchCommand(terminal));
        root.Subcommands.Add(new PlotRaysCommand());
        root.Subcommands.Add(new VideoCommand(terminal));
        root.Subcommands.Add(new PreviewCommand());
        root.Subcommands.Add(new PathCommand(terminal));
        root.Subcommands.Add(new DemoCommand(terminal));
        root.Subcommands.Add(new SceneCommand());
        Placeholders(root);
        return root;
    }

    /// <summary>
    /// One placeholder style in every command's help: an option without a name of its own gets one from its type
    /// (NUMBER, N, TEXT, FILE, FOLDER), never System.CommandLine's lower-case option name.
    /// </summary>
    private static void Placeholders(Command command)
    {
        foreach (Option option in command.Options)
        {
            if (option.HelpName is null && option.ValueType != typeof(bool))
            {
                Type type = Nullable.GetUnderlyingType(option.ValueType) ?? option.ValueType;
                option.HelpName = type == typeof(int) || type == typeof(long) ? "N"
                    : type == typeof(double) ? "NUMBER"
                    : type == typeof(FileInfo) ? "FILE"
                    : type == typeof(DirectoryInfo) ? "FOLDER"
                    : "TEXT";
            }
        }

        foreach (Command sub in command.Subcommands)
        {
            Placeholders(sub);
        }
    }

    /// <summary>"control reset ": the words that name the command a parse reached, for its help.</summary>
    private static string CommandPath(System.CommandLine.Parsing.CommandResult result)
    {
        var names = new List<string>();
        for (System.CommandLine.Parsing.SymbolResult? r = result; r is not null; r = r.Parent)
        {
            if (r is System.CommandLine.Parsing.CommandResult c && c.Command is not RootCommand)
            {
                names.Insert(0, c.Command.Name);
            }
        }

        return names.Count == 0 ? string.Empty : string.Join(' ', names) + " ";
    }

    /// <summary>"unknown option '--spn' (did you mean --spin?)": a parse error, with the nearest name the command knows.</summary>
    private static string Explain(ParseResult parse, System.CommandLine.Parsing.ParseError e)
    {
        Command command = parse.CommandResult.Command;
        foreach (string token in parse.UnmatchedTokens)
        {
            if (e.Message.Contains($"'{token}'", StringComparison.Ordinal))
            {
                IEnumerable<string> names = token.StartsWith('-')
                    ? command.Options.SelectMany(o => o.Aliases.Prepend(o.Name))
                    : command.Subcommands.Select(c => c.Name);
                string what = token.StartsWith('-') ? "option" : command.Subcommands.Count > 0 ? "command" : "argument";
                return Rendering.Parameters.DidYouMean(token, names) is string near
                    ? $"unknown {what} '{token}' (did you mean {near}?)"
                    : e.Message;
            }
        }

        return e.Message;
    }

    /// <summary>Parses and runs <paramref name="args"/>.</summary>
    /// <param name="args">Arguments.</param>
    /// <param name="output">Standard output.</param>
    /// <param name="error">Standard error.</param>
    /// <param name="terminal">Where the output goes (default: redirected, plain lines).</param>
    /// <returns>The exit code.</returns>
    public static int Run(IReadOnlyList<string> args, TextWriter output, TextWriter error, Terminal? terminal = null)
    {
        ArgumentNullException.ThrowIfNull(output);
        ArgumentNullException.ThrowIfNull(error);
        RootCommand root = BuildRoot(terminal);
        ParseResult parse = root.Parse(args);
        if (parse.Errors.Count > 0)
        {
            foreach (System.CommandLine.Parsing.ParseError e in parse.Errors)
            {
                error.WriteLine("error: " + Explain(parse, e));
            }

            error.WriteLine($"Run 'graviray {CommandPath(parse.CommandResult)}--help' for usage.");
            return ExitBadInput;
        }

        var configuration = new InvocationConfiguration { Output = output, Error = error, EnableDefaultExceptionHandler = false };
        try
        {
            return parse.Invoke(configuration);
        }
        catch (Exception e) when (ExitCodeOf(e) is int code)
        {
            error.WriteLine("error: " + e.Message);
            return code;
        }
    }

    /// <summary>
    /// The one map from what a command throws to the process's exit code; the message is printed as it stands (each
    /// names its option, file and line). Anything else is a bug and ends the process with the runtime's report.
    /// </summary>
    /// <param name="e">The exception.</param>
    /// <returns>The exit code, or null for an exception that is not a command's outcome.</returns>
    public static int? ExitCodeOf(Exception e) => e switch
    {
        // Bad input, found before anything on disk changed: options, control files, scene files, textures, paths that
        // are not regular files, output folders that cannot be used.
        UsageException or ControlFileException or TextureException or FileProblemException or OutputFolderException => ExitBadInput,

        // The machine: a lock held too long, a read or write that failed, a permission refused.
        ControlLockTimeoutException or IOException or UnauthorizedAccessException => ExitFailure,
        _ => null,
    };
}

/// <summary>Bad input found by a command: reported with exit code 2.</summary>
public sealed class UsageException : Exception
{
    /// <summary>Creates the exception.</summary>
    /// <param name="message">What is wrong, naming the option, file and line.</param>
    public UsageException(string message)
        : base(message)
    {
    }

    /// <summary>Creates the exception.</summary>
    public UsageException()
    {
    }

    /// <summary>Creates the exception.</summary>
    /// <param name="message">The message.</param>
    /// <param name="innerException">The cause.</param>
    public UsageException(string message, Exception innerException)
        : base(message, innerException)
    {
    }
}
