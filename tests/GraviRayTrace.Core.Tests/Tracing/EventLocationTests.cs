using GraviRayTrace.Rendering;
using GraviRayTrace.Scenes;
using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class EventLocationTests
{
    [Fact]
    public void AnEventCostsAboutTwoCashKarpStepsBeyondItsTrial()
    {
        // Sky rays of a 2015-path frame, each ending in an escape after its equator crossings. Every right-hand side not
        // spent on accepted steps (six each), rejected trials (five), the start (two) or a crossing's refresh (one) went
        // to locating events, five per Cash-Karp step: the trial that found the event, and the search's steps but the
        // committed last. Started from the secant and run to full precision, then stepped to once more, this was 4.7
        // steps per event; from the Hermite root and ended at a thousandth of the tolerance, 2.3.
        SceneDescription scene = new DefaultPathSceneGenerator().Frame(new SceneDescription(), 4648, 25);
        var camera = new Camera(scene, 1600, 1200);
        TraceSettings settings = camera.Settings;
        TraceBounds bounds = camera.Bounds(settings);
        long locating = 0;
        int events = 0;
        for (int j = 0; j < 8; j++)
        {
            for (int i = 0; i < 8; i++)
            {
                RayResult result = RayTracer.Trace(camera.RayThrough(20 + (200 * i), 20 + (150 * j)).Start, bounds, settings);
                if (result.Outcome != RayOutcome.Escaped)
                {
                    continue;
                }

                locating += result.RhsEvaluations - (6L * result.Steps) - (5L * result.RejectedSteps) - 2 - result.Crossings;
                events += result.Crossings + 1;
            }
        }

        Assert.True(events >= 60, $"only {events} events");
        double stepsPerEvent = locating / 5.0 / events;
        Assert.True(stepsPerEvent <= 3, $"{stepsPerEvent:F2} Cash-Karp steps per event");
    }
}
