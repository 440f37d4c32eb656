using System;
using System.IO;

namespace GraviRayTrace.Tests;

/// <summary>The working tree the tests run in (found above the test binaries).</summary>
internal static class Repository
{
    public static string Root
    {
        get
        {
            for (DirectoryInfo? d = new(AppContext.BaseDirectory); d is not null; d = d.Parent)
            {
                if (File.Exists(Path.Combine(d.FullName, "GraviRayTrace.sln")))
                {
                    return d.FullName;
                }
            }

            throw new DirectoryNotFoundException("GraviRayTrace.sln not found above " + AppContext.BaseDirectory);
        }
    }
}
