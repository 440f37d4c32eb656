using System;
using System.CommandLine;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using GraviRayTrace.Queue;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// <c>graviray demo</c>: the README's first command. It renders <c>controls/demo.control</c>'s frames from a fresh
/// copy in a folder git ignores, so that every run does the same and the working tree stays clean, then writes a
/// preview GIF, a contact sheet and, where ffmpeg is installed, the MP4. Started again while a copy is unfinished
/// (on another terminal or machine sharing the folder), it joins that copy as one more worker.
/// </summary>
public sealed class DemoCommand : Command
{
    private readonly Terminal _terminal;

    /// <summary>Creates the command.</summary>
    /// <param name="terminal">Where the command's output goes (a terminal: live progress).</param>
    public DemoCommand(Terminal? terminal = null)
        : base("demo", "Render the demo clip (controls/demo.control) from a fresh copy in a folder of its own, then its preview, contact sheet and (with ffmpeg) MP4.")
    {
        _terminal = terminal ?? Terminal.Redirected;
        Options.Add(OutputOption);
        Options.Add(TemplateOption);
        Options.Add(ThreadsOption);
        SetAction(Execute);
    }

    /// <summary>Gets --output.</summary>
    public Option<DirectoryInfo> OutputOption { get; } = new("--output", "-o") { Description = "The folder for the copy, its frames and the results (git ignores the default).", DefaultValueFactory = _ => new DirectoryInfo("demo"), HelpName = "FOLDER" };

    /// <summary>Gets --template.</summary>
    public Option<FileInfo?> TemplateOption { get; } = new("--template") { Description = "The control file to copy (default: controls/demo.control of the working tree). It is never changed.", HelpName = "CONTROL_FILE" };

    /// <summary>Gets --threads.</summary>
    public Option<int> ThreadsOption { get; } = new("--threads") { Description = "Threads; 0 means all cores.", DefaultValueFactory = _ => 0 };

    /// <summary>controls/demo.control of the working tree (from the current folder up), or beside the program.</summary>
    private static string Template()
    {
        string path = ShippedFiles.Find("controls", "demo.control");
        return File.Exists(path) ? path : throw new UsageException("controls/demo.control not found: run graviray demo from the repository (or a folder below it)");
    }

    private int Execute(ParseResult parse)
    {
        TextWriter output = parse.InvocationConfiguration.Output, error = parse.InvocationConfiguration.Error;
        DirectoryInfo folder = parse.GetValue(OutputOption)!;
        string threads = parse.GetValue(ThreadsOption).ToString(System.Globalization.CultureInfo.InvariantCulture);
        Directory.CreateDirectory(folder.FullName);
        string control = Path.Combine(folder.FullName, "demo.control");
        var store = new ControlStore(control);

        // A fresh copy unless one is being rendered: every frame pending, comments and layout as in the template.
        // Both steps are under the lock, so two demos started at once make one copy and share it.
        string template = parse.GetValue(TemplateOption)?.FullName ?? Template();
        ControlFile copy;
        try
        {
            copy = new ControlStore(template).Read();
        }
        catch (ControlFileException e)
        {
            throw new UsageException("--template: " + e.Message, e);
        }

        copy = copy.WithFrames(copy.Frames.Keys.Select(f => new KeyValuePair<int, FrameEntry>(f, FrameEntry.Pending)));
        bool fresh;
        try
        {
            store.Create(copy);
            fresh = true;
        }
        catch (IOException) when (File.Exists(control))
        {
            fresh = store.Update(current => current.Frames.Values.All(e => e.Status is FrameStatus.Finished or FrameStatus.Failed) ? (copy, true) : ((ControlFile?)null, false));
        }

        if (fresh)
        {
            output.WriteLine($"{control}: a fresh copy of {template}");
        }
        else
        {
            output.WriteLine($"{control}: joining the copy being rendered");
        }

        // --wait: a demo killed earlier left frames processing; this one finishes them once their leases lapse, so
        // it always ends with the whole clip.
        int code = GravirayCli.Run(["render", control, "--threads", threads, "--wait"], output, error, _terminal);
        if (code != GravirayCli.ExitOk)
        {
            return code;
        }

        code = GravirayCli.Run(["preview", control], output, error, _terminal);
        if (code != GravirayCli.ExitOk)
        {
            return code;
        }

        if (!OnPath("ffmpeg"))
        {
            output.WriteLine("no ffmpeg on PATH, so no MP4: " + VideoCommand.InstallHint + "; then graviray video " + control);
            return GravirayCli.ExitOk;
        }

        return GravirayCli.Run(["video", control], output, error, _terminal);
    }

    private static bool OnPath(string program) =>
        (Environment.GetEnvironmentVariable("PATH") ?? string.Empty).Split(Path.PathSeparator)
            .Any(d => File.Exists(Path.Combine(d, program)) || File.Exists(Path.Combine(d, program + ".exe")));
}
