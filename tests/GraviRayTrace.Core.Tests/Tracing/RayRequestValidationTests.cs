using GraviRayTrace.Tracing;
using Xunit;

namespace GraviRayTrace.Tests.Tracing;

public class RayRequestValidationTests
{
    [Theory]
    [InlineData("{\"id\":1,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}", "spin", "missing key 'spin'")]
    [InlineData("{\"id\":1,\"spin\":0.5,\"inclination\":80,\"alpha\":1,\"beta\":1}", "distance", "missing key 'distance'")]
    [InlineData("{\"id\":1,\"spin\":1.0,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}", "spin", "|spin| must be < 1")]
    [InlineData("{\"id\":1,\"spin\":-1.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}", "spin", "|spin| must be < 1")]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":180.5,\"alpha\":1,\"beta\":1}", "inclination", null)]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":-1,\"alpha\":1,\"beta\":1}", "inclination", null)]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1.5,\"inclination\":80,\"alpha\":1,\"beta\":1}", "distance", null)]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1,\"discInner\":30,\"discOuter\":20}", "discInner", null)]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1,\"discInner\":20,\"discOuter\":20}", "discInner", "the disc's inner radius (20) must be below its outer radius (20)")]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":80,\"alpha\":\"x\",\"beta\":1}", "alpha", null)]
    [InlineData("{\"id\":1,\"spin\":0.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1,\"tolerance\":0.5}", "tolerance", null)]
    [InlineData("{\"id\":1,\"spin\":0.0,\"distance\":4,\"inclination\":90,\"alpha\":9,\"beta\":0}", "beta", null)]
    [InlineData("{\"id\":1,\"spin\":NaN,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}", "line", null)]
    [InlineData("[1,2]", "line", null)]
    public void BadLinesNameTheirField(string json, string field, string? message)
    {
        RayLine line = RayJson.Parse(json, TraceSettings.Default);
        Assert.False(line.IsValid);
        Assert.Equal(field, line.Field);
        if (message is not null)
        {
            Assert.Equal(message, line.Error);
        }
    }

    [Fact]
    public void NoPhotonAtTheObserverIsAnError()
    {
        // At r0 = 4 in Schwarzschild, U(u0) = 1 - b^2 u0^2 (1 - 2 u0) < 0 for b > 4 / sqrt(1/2) = 5.66.
        Assert.NotNull(new RayRequest(0, 4, 90, 5.7, 0).Validate(TraceSettings.Default));
        Assert.Null(new RayRequest(0, 4, 90, 5.6, 0).Validate(TraceSettings.Default));
    }

    [Fact]
    public void AValidLineKeepsItsIdAndOptionalFields()
    {
        RayLine line = RayJson.Parse("{\"id\":\"x-1\",\"spin\":0.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":2,\"discOuter\":20,\"tolerance\":1e-7,\"note\":\"ignored\"}", TraceSettings.Default);
        Assert.True(line.IsValid, line.Error);
        Assert.Equal("\"x-1\"", line.IdJson);
        Assert.Equal(20, line.Request.DiscOuter);
        Assert.Equal(1e-7, line.Request.Tolerance);
        Assert.True(line.Request.HasDisc);
        Assert.Equal(GraviRayTrace.Spacetime.Kerr.Isco(0.5, true), line.Request.EffectiveDiscInner);
    }

    [Fact]
    public void ResultsAreWrittenWithNullsWhereTheOutcomeHasNoValue()
    {
        RayResult horizon = RayTracer.Trace(new RayRequest(0.9, 1000, 80, 0.5, 0.5), TraceSettings.Default);
        string json = RayJson.FormatResult("7", horizon);
        Assert.StartsWith("{\"id\":7,\"outcome\":\"horizon\",\"theta\":null,\"phi\":null,\"r\":null,\"crossings\":0,", json);
    }
}
