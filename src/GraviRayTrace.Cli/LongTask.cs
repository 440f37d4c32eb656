using System;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using Spectre.Console;

namespace GraviRayTrace.Cli;

/// <summary>
/// Progress of a long command (a large still, a bench, a video): on a terminal a live Spectre.Console bar with the
/// percentage and an ETA; redirected, a plain line at most every 5 s (and none for work done within 2 s), on the
/// writer given, so a script's log shows how far it is without drowning in lines.
/// </summary>
internal static class LongTask
{
    /// <summary>Runs work that reports its progress as a fraction from 0 to 1 (from any thread).</summary>
    /// <typeparam name="T">The work's result.</typeparam>
    /// <param name="terminal">Where the output goes: a live bar on a terminal, else plain lines.</param>
    /// <param name="log">Where plain lines go when not on a terminal (standard error for a command whose output is a file).</param>
    /// <param name="description">What is being done.</param>
    /// <param name="work">The work, given the progress callback.</param>
    /// <returns>The work's result.</returns>
    public static T Run<T>(Terminal terminal, TextWriter log, string description, Func<Action<double>, T> work)
    {
        if (terminal.Interactive)
        {
            T result = default!;
            AnsiConsole.Progress()
                .AutoClear(true)
                .Columns(new TaskDescriptionColumn(), new ProgressBarColumn(), new PercentageColumn(), new RemainingTimeColumn(), new SpinnerColumn())
                .Start(context =>
                {
                    ProgressTask task = context.AddTask(Markup.Escape(description), maxValue: 1);
                    result = work(fraction => task.Value = Math.Clamp(fraction, 0, 1));
                    task.Value = 1;
                });
            return result;
        }

        var lines = new PlainLines(log, description);
        return work(lines.Report);
    }

    /// <summary>
    /// The one way graviray writes a time left: h:mm:ss, with whole days in front when there are any ("2 d 03:04:05"),
    /// so that a film's ETA of 30 hours does not read as 06:00:00.
    /// </summary>
    /// <param name="left">The time left.</param>
    /// <returns>The text.</returns>
    public static string Eta(TimeSpan left)
    {
        TimeSpan t = left < TimeSpan.Zero ? TimeSpan.Zero : TimeSpan.FromSeconds(Math.Round(left.TotalSeconds));
        return t.Days > 0
            ? string.Create(CultureInfo.InvariantCulture, $"{t.Days} d {t.Hours:D2}:{t.Minutes:D2}:{t.Seconds:D2}")
            : string.Create(CultureInfo.InvariantCulture, $"{t.Hours}:{t.Minutes:D2}:{t.Seconds:D2}");
    }

    /// <summary>Plain progress lines with an ETA from the rate so far.</summary>
    private sealed class PlainLines(TextWriter log, string description)
    {
        private readonly Stopwatch _watch = Stopwatch.StartNew();
        private readonly object _lock = new();
        private double _lastLine = -3;

        public void Report(double fraction)
        {
            double seconds = _watch.Elapsed.TotalSeconds;
            if (seconds < _lastLine + 5 || !(fraction > 0) || fraction >= 1)
            {
                return;
            }

            lock (_lock)
            {
                if (seconds < _lastLine + 5)
                {
                    return;
                }

                _lastLine = seconds;
                TimeSpan eta = TimeSpan.FromSeconds(seconds * (1 - fraction) / fraction);
                log.WriteLine(string.Create(CultureInfo.InvariantCulture, $"{description}: {fraction * 100:F0} % after {seconds:F0} s, about {Eta(eta)} left"));
                log.Flush();
            }
        }
    }
}
