using System;
using System.Runtime.ExceptionServices;
using System.Threading;

namespace GraviRayTrace.Rendering;

/// <summary>One row of a render stage.</summary>
internal interface IRowOperation
{
    /// <summary>Does the row's work.</summary>
    /// <param name="y">The row.</param>
    void Invoke(int y);
}

/// <summary>A stage of a render: its rows, and what each row needs of the stage before it.</summary>
/// <param name="Operation">The row's work.</param>
/// <param name="Rows">How many rows.</param>
/// <param name="Needs">
/// The last row of the stage before that a row must wait for (every row from 0 to it), or null for none: every row of
/// the stage before whose output this row reads, and every one that reads what this row overwrites.
/// </param>
/// <param name="Weight">The stage's share of the progress.</param>
internal readonly record struct RowStage(IRowOperation Operation, int Rows, Func<int, int>? Needs, double Weight);

/// <summary>
/// Runs a render's stages of rows on several threads with no barrier between the stages: a row starts as soon as the
/// rows of the stage before that it needs are done, so no thread waits at a stage's end while another finishes that
/// stage's last rows. With a barrier after each stage, that waiting was 5 to 9 % of a 2015-path frame on 2 cores
/// (a row of High's fill can hold 6,000 rays).
/// </summary>
/// <remarks>
/// <para>Invariants, all under one lock: a stage hands out its rows in order, each once; a row is handed out only
/// when rows 0 to <see cref="RowStage.Needs"/> of the stage before are done (its done prefix reaches past them); the
/// earliest stage with a row ready goes first, so the order is the barrier's order, less its waits. A thread finding
/// nothing ready waits for a row to finish; one can always be ready once the rows in flight are done (the first
/// stage needs nothing), so the threads cannot all wait.</para>
/// <para>The image does not depend on the threads: a row reads only rows that are done, and the rows that read what it
/// writes wait for it (<see cref="RowStage.Needs"/>), so each row sees the same inputs whatever the order. The lock
/// orders a row's writes before the reads of the rows that wait for it.</para>
/// </remarks>
internal sealed class RowPipeline
{
    private readonly RowStage[] _stages;
    private readonly StageProgress[] _progress;
    private readonly object _gate = new();
    private int _unclaimed;
    private int _waiting;
    private ExceptionDispatchInfo? _failure;

    /// <summary>Prepares the stages, in order.</summary>
    /// <param name="stages">The stages; the first one's <see cref="RowStage.Needs"/> is not read.</param>
    public RowPipeline(params RowStage[] stages)
    {
        _stages = stages;
        _progress = new StageProgress[stages.Length];
        for (int s = 0; s < stages.Length; s++)
        {
            _progress[s] = new StageProgress(new bool[stages[s].Rows]);
            _unclaimed += stages[s].Rows;
        }
    }

    /// <summary>Runs every row: on this thread and on up to <paramref name="threads"/> - 1 threads of its own.</summary>
    /// <param name="threads">Threads in all, at least 1.</param>
    /// <param name="progress">Called after each row with the weighted fraction done (from any thread), or null.</param>
    /// <param name="cancel">Checked before each row; cancelling throws OperationCanceledException here.</param>
    /// <remarks>
    /// The helpers are threads of their own, not the thread pool's: a busy pool (a test host, a worker's own timers)
    /// would start them late and leave the frame to one core.
    /// </remarks>
    public void Run(int threads, Action<double>? progress, CancellationToken cancel)
    {
        var helpers = new Thread[Math.Max(0, Math.Min(threads, _unclaimed) - 1)];
        for (int i = 0; i < helpers.Length; i++)
        {
            helpers[i] = new Thread(() => Work(progress, cancel)) { IsBackground = true, Name = "graviray render" };
            helpers[i].Start();
        }

        Work(progress, cancel);

        // Work never throws (a row's exception is kept and ends every thread's loop).
        foreach (Thread helper in helpers)
        {
            helper.Join();
        }

        _failure?.Throw();
    }

    private void Work(Action<double>? progress, CancellationToken cancel)
    {
        while (true)
        {
            int stage, row;
            lock (_gate)
            {
                while (!TryClaim(out stage, out row))
                {
                    if (_failure is not null || _unclaimed == 0)
                    {
                        return;
                    }

                    _waiting++;
                    Monitor.Wait(_gate);
                    _waiting--;
                }
            }

            try
            {
                cancel.ThrowIfCancellationRequested();
                _stages[stage].Operation.Invoke(row);
            }
            catch (Exception e)
            {
                Fail(e);
                return;
            }

            double fraction;
            lock (_gate)
            {
                StageProgress done = _progress[stage];
                done.Rows[row] = true;
                done.Count++;
                while (done.Prefix < done.Rows.Length && done.Rows[done.Prefix])
                {
                    done.Prefix++;
                }

                fraction = Fraction();
                if (_waiting > 0)
                {
                    Monitor.PulseAll(_gate);
                }
            }

            try
            {
                progress?.Invoke(fraction);
            }
            catch (Exception e)
            {
                // The caller's callback fails as a row would: on a helper thread it must not escape the thread.
                Fail(e);
                return;
            }
        }
    }

    /// <summary>Keeps the first failure and ends every thread's loop (each returns at its next claim).</summary>
    private void Fail(Exception e)
    {
        lock (_gate)
        {
            _failure ??= ExceptionDispatchInfo.Capture(e);
            Monitor.PulseAll(_gate);
        }
    }

    /// <summary>Hands out the earliest stage's next row, if it is ready; under the lock.</summary>
    private bool TryClaim(out int stage, out int row)
    {
        if (_failure is null)
        {
            for (int s = 0; s < _stages.Length; s++)
            {
                StageProgress p = _progress[s];
                if (p.Next < p.Rows.Length && (s == 0 || _stages[s].Needs is not Func<int, int> needs || _progress[s - 1].Prefix > needs(p.Next)))
                {
                    stage = s;
                    row = p.Next++;
                    _unclaimed--;
                    return true;
                }
            }
        }

        stage = -1;
        row = -1;
        return false;
    }

    /// <summary>The weighted fraction of rows done; under the lock.</summary>
    private double Fraction()
    {
        double fraction = 0;
        for (int s = 0; s < _stages.Length; s++)
        {
            fraction += _stages[s].Weight * _progress[s].Count / Math.Max(1, _progress[s].Rows.Length);
        }

        return fraction;
    }

    /// <summary>A stage's rows handed out, done, and its done prefix (rows 0 to Prefix - 1 all done).</summary>
    private sealed class StageProgress(bool[] rows)
    {
        public bool[] Rows { get; } = rows;

        public int Next { get; set; }

        public int Count { get; set; }

        public int Prefix { get; set; }
    }
}
