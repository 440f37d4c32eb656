using System.Collections.Generic;
using System.Globalization;

namespace GraviRayTrace.Cli.Commands;

/// <summary>
/// The built-in sample batch of <c>graviray trace --sample</c>: a row across the benchmark scene
/// (spin 0.9, r0 = 1000, inclination 80, disc ISCO..20) and a few rays that are hard for integrators.
/// </summary>
internal static class SampleRays
{
    public static IEnumerable<string> Lines()
    {
        for (int i = -6; i <= 6; i++)
        {
            double alpha = 2.0 * i;
            yield return string.Create(CultureInfo.InvariantCulture, $"{{\"id\":\"row{i + 7:00}\",\"spin\":0.9,\"distance\":1000,\"inclination\":80,\"alpha\":{alpha:R},\"beta\":2,\"discOuter\":20}}");
        }

        yield return "{\"id\":\"polar-observer\",\"spin\":0.7,\"distance\":1000,\"inclination\":0,\"alpha\":0,\"beta\":-6.5}";
        yield return "{\"id\":\"over-the-pole\",\"spin\":0.9,\"distance\":1000,\"inclination\":80,\"alpha\":0,\"beta\":30,\"discOuter\":20}";
        yield return "{\"id\":\"near-extremal\",\"spin\":0.9999,\"distance\":1000,\"inclination\":85,\"alpha\":5,\"beta\":1,\"discOuter\":12}";
        yield return "{\"id\":\"close-observer\",\"spin\":0.9,\"distance\":10,\"inclination\":70,\"alpha\":3,\"beta\":2,\"discInner\":3,\"discOuter\":20}";
        yield return "{\"id\":\"far-observer\",\"spin\":0.5,\"distance\":1000000,\"inclination\":45,\"alpha\":10,\"beta\":10}";
        yield return "{\"id\":\"bad-spin\",\"spin\":1.5,\"distance\":1000,\"inclination\":80,\"alpha\":1,\"beta\":1}";
    }
}
