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

    /// <summary>Lines traced together: a run of consecutive lines of one scene within such a block goes through <see cref="RayTracer.TraceMany"/>.</summary>
    private const int BlockSize = 64;

    /// <summary>Runs the batch.</summary>
    /// <param name="lines">The input lines.</param>
    /// <param name="settings">Integrator settings (a line's own tolerance wins) and the packet width.</param>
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
        var parsed = new RayLine[ChunkSize];
        var starts = new RayStart[ChunkSize];
        var results = new RayResult[ChunkSize];
        string[] outputs = new string[ChunkSize];
        var problems = new BatchProblem?[ChunkSize];
        bool[] unsettled = new bool[ChunkSize];
        var options = new ParallelOptions { MaxDegreeOfParallelism = Math.Max(1, maxDegreeOfParallelism) };
        int rays = 0, errors = 0, undetermined = 0, number = 0;

        void Flush()
        {
            int count = texts.Count;
            Parallel.For(0, (count + BlockSize - 1) / BlockSize, options, block =>
            {
                int first = block * BlockSize, end = Math.Min(count, first + BlockSize);
                for (int i = first; i < end; i++)
                {
                    parsed[i] = RayJson.Parse(texts[i].Text, settings);
                }

                // Runs of valid lines of one scene (all but alpha and beta equal) share their bounds and settings.
                for (int i = first; i < end;)
                {
                    RayLine line = parsed[i];
                    if (!line.IsValid)
                    {
                        outputs[i] = RayJson.FormatError(line.IdJson, line.Field, line.Error!, texts[i].Number);
                        problems[i] = new BatchProblem(texts[i].Number, line.Field, line.Error!);
                        i++;
                        continue;
                    }

                    int runEnd = i + 1;
                    while (runEnd < end && parsed[runEnd].IsValid && SameScene(parsed[runEnd].Request, line.Request))
                    {
                        runEnd++;
                    }

                    for (int k = i; k < runEnd; k++)
                    {
                        starts[k] = parsed[k].Start;
                    }

                    RayTracer.TraceMany(starts.AsSpan(i, runEnd - i), line.Bounds, settings.WithTolerance(line.Request.Tolerance), results.AsSpan(i, runEnd - i));
                    for (int k = i; k < runEnd; k++)
                    {
                        outputs[k] = RayJson.FormatResult(parsed[k].IdJson, results[k]);
                        problems[k] = null;
                        unsettled[k] = results[k].Outcome == RayOutcome.Undetermined;
                    }

                    i = runEnd;
                }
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

    /// <summary>Whether two lines' rays share one scene, so their bounds and settings: everything but where they start.</summary>
    private static bool SameScene(in RayRequest a, in RayRequest b) =>
        a with { Alpha = 0, Beta = 0 } == b with { Alpha = 0, Beta = 0 };
}
