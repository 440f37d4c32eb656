using GraviRayTrace.Scenes;

namespace GraviRayTrace.Cli.Reports;

/// <summary>One frame of a camera path, as <c>graviray path</c> charts it.</summary>
/// <param name="Frame">The frame.</param>
/// <param name="Seconds">Its time.</param>
/// <param name="Scene">Its scene.</param>
internal readonly record struct PathSample(int Frame, double Seconds, SceneDescription Scene);
