using System;
using System.Collections.Concurrent;
using System.Diagnostics;
using System.Threading;
using GraviRayTrace.Rendering;
using Xunit;

namespace GraviRayTrace.Tests.Rendering;

public class RowPipelineTests
{
    [Theory]
    [InlineData(1)]
    [InlineData(2)]
    [InlineData(4)]
    [InlineData(9)]
    public void EveryRowRunsOnceAndOnlyAfterTheRowsItNeeds(int threads)
    {
        // Three stages; each row of stage 1 needs the next row of stage 0, each of stage 2 the two next of stage 1. The
        // last row of stage 0 is slow and the rest fast, so a row handed out before its needs were done would see them
        // unfinished.
        const int rows = 40;
        var done = new int[3][];
        var runs = new int[3][];
        for (int s = 0; s < 3; s++)
        {
            done[s] = new int[rows];
            runs[s] = new int[rows];
        }

        var violations = new ConcurrentBag<string>();
        Func<int, int> next = r => Math.Min(r + 1, rows - 1), twoNext = r => Math.Min(r + 2, rows - 1);
        var pipeline = new RowPipeline(
            new RowStage(new Recording(0, done, runs, violations, null, r => r == rows - 1 ? 50 : 0), rows, null, 0.5),
            new RowStage(new Recording(1, done, runs, violations, next, _ => 0), rows, next, 0.25),
            new RowStage(new Recording(2, done, runs, violations, twoNext, _ => 0), rows, twoNext, 0.25));
        var seen = new ConcurrentBag<double>();

        pipeline.Run(threads, seen.Add, CancellationToken.None);

        Assert.Empty(violations);
        Assert.All(runs, stage => Assert.All(stage, count => Assert.Equal(1, count)));
        Assert.Equal(3 * rows, seen.Count);
        Assert.Equal(1, Assert.Single(seen, f => f == 1.0), 12);
    }

    [Theory]
    [InlineData(1)]
    [InlineData(3)]
    public void ARowsExceptionEndsTheRunAndIsRethrownAsItself(int threads)
    {
        var pipeline = new RowPipeline(
            new RowStage(new Throwing(17), 30, null, 1),
            new RowStage(new Throwing(-1), 30, r => r, 0));
        Assert.Throws<InvalidOperationException>(() => pipeline.Run(threads, null, CancellationToken.None));
    }

    [Fact]
    public void AFailingProgressCallbackIsRethrownOnTheCallersThreadNotLostOnAHelper()
    {
        // Called from any thread: on a helper an escaping exception would end the process.
        var pipeline = new RowPipeline(new RowStage(new Throwing(-1), 200, null, 1));
        int calls = 0;
        void Progress(double fraction)
        {
            if (Interlocked.Increment(ref calls) == 50)
            {
                throw new FormatException("progress");
            }
        }

        Assert.Throws<FormatException>(() => pipeline.Run(4, Progress, CancellationToken.None));
    }

    [Fact]
    public void CancellingStopsTheRunWithOperationCanceled()
    {
        using var cancel = new CancellationTokenSource();
        var started = new int[1];
        var pipeline = new RowPipeline(new RowStage(new Cancelling(cancel, started), 1000, null, 1));
        Assert.ThrowsAny<OperationCanceledException>(() => pipeline.Run(2, null, cancel.Token));

        // Rows check the token before they start, so the run stops long before its thousand rows (how soon depends on
        // how many the other thread starts while the token is being cancelled).
        Assert.InRange(Volatile.Read(ref started[0]), 5, 999);
    }

    private sealed class Recording(int stage, int[][] done, int[][] runs, ConcurrentBag<string> violations, Func<int, int>? needs, Func<int, int> milliseconds) : IRowOperation
    {
        public void Invoke(int y)
        {
            Interlocked.Increment(ref runs[stage][y]);
            if (needs is not null)
            {
                for (int r = 0; r <= needs(y); r++)
                {
                    if (Volatile.Read(ref done[stage - 1][r]) == 0)
                    {
                        violations.Add($"stage {stage} row {y} started before row {r} of stage {stage - 1} was done");
                    }
                }
            }

            var watch = Stopwatch.StartNew();
            while (watch.ElapsedMilliseconds < milliseconds(y))
            {
                Thread.SpinWait(100);
            }

            Volatile.Write(ref done[stage][y], 1);
        }
    }

    private sealed class Throwing(int row) : IRowOperation
    {
        public void Invoke(int y)
        {
            if (y == row)
            {
                throw new InvalidOperationException("row " + y);
            }
        }
    }

    private sealed class Cancelling(CancellationTokenSource cancel, int[] started) : IRowOperation
    {
        public void Invoke(int y)
        {
            if (Interlocked.Increment(ref started[0]) == 5)
            {
                cancel.Cancel();
            }
        }
    }
}
