using System.CommandLine;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Jobs;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray scene schema</c>: the JSON Schema of scene files, for editors that complete and check them.</summary>
public sealed class SceneCommand : Command
{
    /// <summary>Creates the command.</summary>
    public SceneCommand()
        : base("scene", "Scene files (the keyframes of a camera path).")
    {
        var output = new Option<FileInfo?>("--output", "-o") { Description = "Write the schema to this file (default: standard output). Point a scene file's \"$schema\" at it, or your editor's JSON schema setting.", HelpName = "FILE.json" };
        var schema = new Command("schema", "Print the JSON Schema of scene files, made from the parameter table (controls/scene.schema.json is a copy).") { output };
        schema.SetAction(parse =>
        {
            string text = SceneSchema.Text();
            if (parse.GetValue(output) is FileInfo file)
            {
                OutputFiles.Check("--output", file);
                AtomicFile.WriteAllText(file.FullName, text);
            }
            else
            {
                parse.InvocationConfiguration.Output.Write(text);
            }

            return GravirayCli.ExitOk;
        });
        Subcommands.Add(schema);
    }
}
