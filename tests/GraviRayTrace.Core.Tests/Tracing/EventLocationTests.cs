using System;
using GraviRayTrace.Numerics;
using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Spacetime;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class EventLocationTests
{
    [Fact]
    public void AnEventCostsOneCashKarpStepAndOneEvaluationBeyondItsTrial()
    {
        // Sky rays of a 2015-path frame, each ending in an escape after its equator crossings. Every right-hand side not
        // spent on accepted steps (six each), rejected trials (five), the start (two) or a crossing's refresh (one) went
        // to locating events, counted here in Cash-Karp steps of five: the trial that found the event, and the search's
        // steps but the committed last. Started from the secant and run to full precision, then stepped to once more,
        // this was 4.7 steps per event; from the Hermite root and ended at a thousandth of the tolerance, 2.3; with
        // Newton's last correction taken as an Euler step (one evaluation) where that is as close, 1.2; with escapes and
        // crossings aimed at (the tests below), 0.2.
        (long locating, int events) = LocatingEvaluations(4648, 8, 8, 20, 200, 150, result => true);
        Assert.True(events >= 60, $"only {events} events");
        double stepsPerEvent = locating / 5.0 / events;
        Assert.True(stepsPerEvent <= 1.5, $"{stepsPerEvent:F2} Cash-Karp steps per event");
    }

    [Fact]
    public void NewtonsLastCorrectionIsAnEulerStepOnlyWhereThatIsAsCloseAsTheSearchAsks()
    {
        // A sky ray's first step, and the state a fifth of the way along it: f's change over the fifth sets the Euler
        // step's error, which grows with the correction squared.
        var camera = new Camera(new SceneDescription(), 640, 480);
        RayStart start = camera.RayThrough(100.5, 200.5).Start;
        var system = new KerrPhotonSystem(start.Constants);
        var integrator = new CashKarpIntegrator<KerrPhotonSystem, KerrState>(system, new StepControl(1e-9, 1e-9, TraceSettings.MinStep, TraceSettings.MaxStep));
        integrator.Reset(start.State);
        double t = integrator.InitialStep() / 5;
        integrator.StepExact(t);
        KerrState y = integrator.Proposed, f = default;
        system.Evaluate(y, ref f);

        // A correction a millionth of the step: the located state is y + delta f, bit for bit.
        double small = 1e-6 * t;
        Assert.True(RayTracer.EulerFinish(integrator.State, integrator.Derivative, y, f, KerrPhotonSystem.PU, t, small, 1e-9, out KerrState located));
        for (int i = 0; i < KerrPhotonSystem.StateSize; i++)
        {
            Assert.Equal(y[i] + (small * f[i]), located[i]);
        }

        // A hundredth of the step: the Euler step would err by far more than a thousandth of the tolerance.
        Assert.False(RayTracer.EulerFinish(integrator.State, integrator.Derivative, y, f, KerrPhotonSystem.PU, t, 1e-2 * t, 1e-9, out _));

        // At a looser tolerance the same correction may be taken: the bound follows the tolerance.
        Assert.True(RayTracer.EulerFinish(integrator.State, integrator.Derivative, y, f, KerrPhotonSystem.PU, t, 1e-4 * t, 1e-5, out _));
        Assert.False(RayTracer.EulerFinish(integrator.State, integrator.Derivative, y, f, KerrPhotonSystem.PU, t, 1e-4 * t, 1e-12, out _));
    }

    [Fact]
    public void AnAimedEscapeCostsItsTrialAndOneEvaluation()
    {
        // Sky rays of a 2015-path frame that escape without crossing the equator: every right-hand side not spent on
        // accepted steps (six each, the escape's trial among them), rejected trials (five) or the start (two) went to
        // locating the escape. Located by the search, that is its Cash-Karp step and an Euler step's evaluation (six);
        // aimed past infinity, the Euler step back from the trial's end alone (one).
        (long locating, int escapes) = LocatingEvaluations(0, 16, 12, 50, 100, 100, result => result.Crossings == 0);
        Assert.True(escapes >= 40, $"only {escapes} escapes");
        double perEscape = (double)locating / escapes;
        Assert.True(perEscape <= 1.5, $"{perEscape:F2} evaluations per escape");
    }

    [Theory]
    [InlineData(0.0, 0.0, 27.0, 0.01)]
    [InlineData(0.0, 4.0, 30.0, 0.03)]
    [InlineData(0.9, -6.0, 12.0, 0.02)]
    [InlineData(0.998, 2.0, 40.0, 0.005)]
    public void AnEscapeIsAimedJustPastTheTimeToInfinity(double spin, double lambda, double eta, double u0)
    {
        // An outgoing ray at u0 with U > 0 down to 0 reaches infinity after the Mino time t = the integral of
        // du / sqrt(U(u)) from 0 to u0 (Simpson's rule here, to rounding). The aim must lie past it, so that the trial
        // ends beyond infinity, and no further than twice the root's allowed error.
        var c = new PhotonConstants(spin, lambda, eta);
        Assert.True(c.RadialPotentialPositive(0, u0));
        const int n = 20000;
        double w = u0 / n, sum = 0;
        for (int k = 0; k <= n; k++)
        {
            double weight = k == 0 || k == n ? 1 : k % 2 == 1 ? 4 : 2;
            sum += weight / Math.Sqrt(c.RadialPotential(k * w));
        }

        double exact = sum * w / 3;
        double pu = -Math.Sqrt(c.RadialPotential(u0)), dpu = 0.5 * c.RadialPotentialDerivative(u0);
        AssertAimedJustPast((sign, hTry) => RayTracer.EscapeAim(u0, sign * pu, dpu, c, hTry), exact, "infinity");
    }

    [Theory]
    [InlineData(0.0, 3.0, 27.0, 1.2)]
    [InlineData(0.9, -6.0, 12.0, 1.45)]
    [InlineData(0.998, 0.0, 20.0, 1.0)]
    [InlineData(0.5, 8.0, 3.0, 1.5)]
    public void ACrossingIsAimedJustPastTheTimeToTheEquator(double spin, double lambda, double eta, double chi0)
    {
        // A ray at chi0 moving toward the equator with Theta > 0 up to it reaches it after the Mino time t = the
        // integral of dchi / sqrt(Theta(chi)) from chi0 to pi/2 (Simpson's rule here). The aim must lie past it, and no
        // further than twice the root's allowed error.
        var c = new PhotonConstants(spin, lambda, eta);
        const int n = 20000;
        double w = ((Math.PI / 2) - chi0) / n, sum = 0;
        for (int k = 0; k <= n; k++)
        {
            double chi = chi0 + (k * w);
            double theta = c.PolarPotential(Math.Cos(chi), 1 / (Math.Sin(chi) * Math.Sin(chi)));
            Assert.True(theta > 0, "no turning point before the equator");
            double weight = k == 0 || k == n ? 1 : k % 2 == 1 ? 4 : 2;
            sum += weight / Math.Sqrt(theta);
        }

        double exact = sum * w / 3;
        (double sin, double cos) = DetMath.SinCos(chi0);
        double pChi = Math.Sqrt(c.PolarPotential(cos, 1 / (sin * sin))), dpChi = c.PolarForce(sin, cos, 1 / sin, 1 / (sin * sin));
        AssertAimedJustPast((sign, hTry) => RayTracer.CrossingAim(chi0, sign * pChi, dpChi, c, hTry), exact, "the equator");
    }

    [Fact]
    public void AnAimedCrossingCostsItsTrialAndOneEvaluation()
    {
        // Sky rays of a 2015-path frame that cross the equator off the disc before they escape: beyond accepted steps
        // (six each, each event's trial among them), rejected trials (five), the start (two) and each crossing's refresh
        // (one), an event located by the search costs its Cash-Karp step and an Euler step's evaluation (six), an aimed
        // one the Euler step back from the trial's end alone (one).
        (long locating, int events) = LocatingEvaluations(4648, 16, 12, 50, 100, 100, result => result.Crossings > 0);
        Assert.True(events >= 60, $"only {events} events");
        double perEvent = (double)locating / events;
        Assert.True(perEvent <= 2, $"{perEvent:F2} evaluations per event");
    }

    [Fact]
    public void AnAimIsAStepInsideTheTrialOrNoneWhateverTheNumbers()
    {
        // Hostile numbers as well as ordinary ones (a seeded sweep): spins to +-1, negative eta, states at the poles and
        // far past the equator, momenta of 1e150, zeros, NaN and infinities. An aim is either none (infinity) or a step
        // inside the trial, never NaN, 0 or negative, so a trial capped by it is a trial the step control can take.
        var random = new Random(11);
        double[] specials = [0, -0.0, 1e-300, -1e-300, 1e150, -1e150, double.NaN, double.PositiveInfinity, double.NegativeInfinity];
        double Pick(double scale) => random.Next(8) == 0 ? specials[random.Next(specials.Length)] : (random.NextDouble() - 0.5) * 2 * scale;
        int aimed = 0;
        for (int k = 0; k < 200000; k++)
        {
            double spin = random.Next(4) == 0 ? (random.Next(2) == 0 ? 1 : -1) * (1 - (random.NextDouble() * 1e-6)) : Pick(1);
            var c = new PhotonConstants(double.IsFinite(spin) ? Math.Clamp(spin, -1, 1) : 0.5, Pick(20), Pick(60));
            double hTry = random.Next(8) == 0 ? specials[random.Next(specials.Length)] : random.NextDouble();
            double escape = RayTracer.EscapeAim(Pick(0.2), Pick(2), Pick(5), c, hTry);
            double crossing = RayTracer.CrossingAim(Pick(Math.PI), Pick(10), Pick(50), c, hTry);
            foreach (double aim in new[] { escape, crossing })
            {
                Assert.True(aim == double.PositiveInfinity || (aim > 0 && aim < hTry), $"aim {aim:R} for a trial of {hTry:R}");
                aimed += aim < double.PositiveInfinity ? 1 : 0;
            }
        }

        Assert.True(aimed > 1000, $"only {aimed} aims: the sweep should reach the aims' own work too");
    }

    /// <summary>
    /// An aim (given the momentum's sign and the trial) past the event's exact time and no further than twice the root's
    /// allowed error (the aim's reach, a thousandth); none for a trial that ends before the event, or a ray moving away.
    /// </summary>
    private static void AssertAimedJustPast(Func<double, double, double> aim, double exact, string what)
    {
        double aimed = aim(1, 2 * exact);
        Assert.True(aimed > exact, $"aim {aimed:R} before {what} at {exact:R}");
        Assert.True(aimed - exact <= 2e-3 * exact, $"aim {aimed:R} past {what} at {exact:R} by more than twice the reach");
        Assert.Equal(double.PositiveInfinity, aim(1, 0.9 * exact));
        Assert.Equal(double.PositiveInfinity, aim(-1, 2 * exact));
    }

    /// <summary>
    /// The right-hand sides a path frame's sky rays spent on locating their events (all but those of accepted steps,
    /// rejected trials, the start and each crossing's refresh), and how many events (crossings and the escape) they met.
    /// </summary>
    private static (long Locating, int Events) LocatingEvaluations(int frame, int columns, int rows, double first, double dx, double dy, Func<RayResult, bool> keep)
    {
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), frame, 25);
        var camera = new Camera(scene, 1600, 1200);
        TraceSettings settings = camera.Settings;
        TraceBounds bounds = camera.Bounds(settings);
        long locating = 0;
        int events = 0;
        for (int j = 0; j < rows; j++)
        {
            for (int i = 0; i < columns; i++)
            {
                RayResult result = RayTracer.Trace(camera.RayThrough(first + (dx * i), first + (dy * j)).Start, bounds, settings);
                if (result.Outcome != RayOutcome.Escaped || !keep(result))
                {
                    continue;
                }

                locating += result.RhsEvaluations - (6L * result.Steps) - (5L * result.RejectedSteps) - 2 - result.Crossings;
                events += result.Crossings + 1;
            }
        }

        return (locating, events);
    }
}
