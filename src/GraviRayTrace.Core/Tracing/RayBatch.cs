using System;
using System.Collections.Generic;
using System.Threading.Tasks;

namespace GraviRayTrace.Tracing;

/// <summary>A line of a batch that could not be traced.</summary>
/// <param name="LineNumber">1-based line number.</param>
/// <param name="Field">The field at fault.</param>
/// <param name="Message">What is wrong.</param>
public readonly record struct BatchProblem(int LineNumber, string? Field, string Message);

/// <summary>Counts of a finished batch.</summary>
/// <param name="Rays">Rays traced.</param>
/// <param name="Errors">Lines rejected.</param>
/// <param name="Undetermined">Rays that ended undetermined.</param>
public readonly record struct BatchSummary(int Rays, int Errors, int Undetermined);

/// <summary>
/// Traces a JSON-lines batch on all cores, writing one output line per non-blank input line in
/// input order. Lines are read and traced in chunks, so a batch of any size streams in bounded memory.
/// </summary>
public static class RayBatch
{
    private const int ChunkSize = 4096;

    /// <summary>Runs the batch.</summary>
    /// <param name="lines">The input lines.</param>
    /// <param name="settings">Integrator settings (a line's own tolerance wins).</param>
    /// <param name="maxDegreeOfParallelism">Threads to use; results do not depend on it.</param>
    /// <param name="writeLine">Receives each output line, in order.</param>
    /// <param name="reportProblem">Receives each rejected line.</param>
    /// <returns>Counts.</returns>
    public static BatchSummary Run(
        IEnumerable<string> lines,
        TraceSettings settings,
        int maxDegreeOfParallelism,
        Action<string> writeLine,
        Action<BatchProblem> reportProblem)
    {
        ArgumentNullException.ThrowIfNull(lines);
        ArgumentNullException.ThrowIfNull(writeLine);
        ArgumentNullException.ThrowIfNull(reportProblem);
        settings.Check();

        var texts = new List<(int Number, string Text)>(ChunkSize);
        string[] outputs = new string[ChunkSize];
        var problems = new BatchProblem?[ChunkSize];
        bool[] unsettled = new bool[ChunkSize];
        var options = new ParallelOptions { MaxDegreeOfParallelism = Math.Max(1, maxDegreeOfParallelism) };
        int rays = 0, errors = 0, undetermined = 0, number = 0;

        void Flush()
        {
            int count = texts.Count;
            Parallel.For(0, count, options, i =>
            {
                RayLine line = RayJson.Parse(texts[i].Text, settings);
                if (!line.IsValid)
                {
                    outputs[i] = RayJson.FormatError(line.IdJson, line.Field, line.Error!, texts[i].Number);
                    problems[i] = new BatchProblem(texts[i].Number, line.Field, line.Error!);
                    return;
                }

                RayResult result = RayTracer.Trace(line.Start, line.Bounds, settings.WithTolerance(line.Request.Tolerance));
                outputs[i] = RayJson.FormatResult(line.IdJson, result);
                problems[i] = null;
                unsettled[i] = result.Outcome == RayOutcome.Undetermined;
            });

            for (int i = 0; i < count; i++)
            {
                writeLine(outputs[i]);
                if (problems[i] is BatchProblem problem)
                {
                    errors++;
                    reportProblem(problem);
                }
                else
                {
                    rays++;
                    undetermined += unsettled[i] ? 1 : 0;
                }
            }

            texts.Clear();
        }

        foreach (string text in lines)
        {
            number++;
            if (string.IsNullOrWhiteSpace(text))
            {
                continue;
            }

            texts.Add((number, text));
            if (texts.Count == ChunkSize)
            {
                Flush();
            }
        }

        if (texts.Count > 0)
        {
            Flush();
        }

        return new BatchSummary(rays, errors, undetermined);
    }
}
