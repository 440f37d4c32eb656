using System;
using System.CommandLine;
using System.IO;
using GraviRayTrace.IO;
using GraviRayTrace.Rendering;

namespace GraviRayTrace.Cli.Commands;

/// <summary><c>graviray texture sky|disc</c>: regenerates the shipped textures, deterministically.</summary>
public sealed class TextureCommand : Command
{
    /// <summary>Creates the command.</summary>
    public TextureCommand()
        : base("texture", "Regenerate the shipped textures (textures/sky.png from the star catalogue, textures/disc.png).")
    {
        var sky = new Command("sky", "Make an equirectangular sky from a star catalogue (CSV: hip,ra,dec,mag,bv).");
        sky.Options.Add(CatalogueOption);
        sky.Options.Add(SkyWidthOption);
        sky.Options.Add(SkyOutputOption);
        sky.SetAction(parse =>
        {
            FileInfo catalogue = parse.GetValue(CatalogueOption)!;
            if (FileKinds.InputProblem(catalogue.FullName) is string problem)
            {
                throw new UsageException($"--catalogue: {catalogue.FullName} {problem}");
            }

            OutputFiles.Check("--output", parse.GetValue(SkyOutputOption)!);

            int width = parse.GetValue(SkyWidthOption);
            if (width < 16 || width > 16384 || width % 2 != 0)
            {
                throw new UsageException("--width: must be an even number from 16 to 16384");
            }

            Texture texture = TextureGenerators.Sky(ReadCatalogue(catalogue.FullName), width);
            texture.SavePng(parse.GetValue(SkyOutputOption)!.FullName);
            return GravirayCli.ExitOk;
        });

        var disc = new Command("disc", "Make the procedural disc texture.");
        disc.Options.Add(DiscWidthOption);
        disc.Options.Add(DiscHeightOption);
        disc.Options.Add(DiscOutputOption);
        disc.SetAction(parse =>
        {
            int width = parse.GetValue(DiscWidthOption), height = parse.GetValue(DiscHeightOption);
            OutputFiles.Check("--output", parse.GetValue(DiscOutputOption)!);
            if (width < 4 || height < 4 || width > 16384 || height > 16384)
            {
                throw new UsageException("--width/--height: must be from 4 to 16384");
            }

            TextureGenerators.Disc(width, height).SavePng(parse.GetValue(DiscOutputOption)!.FullName);
            return GravirayCli.ExitOk;
        });

        Subcommands.Add(sky);
        Subcommands.Add(disc);
    }

    private static System.Collections.Generic.IReadOnlyList<Star> ReadCatalogue(string path)
    {
        try
        {
            return TextureGenerators.ReadCatalogue(path);
        }
        catch (FormatException e)
        {
            throw new UsageException("--catalogue: " + e.Message, e);
        }
        catch (FileProblemException e)
        {
            throw new UsageException("--catalogue: " + e.Message, e);
        }
    }

    /// <summary>Gets --catalogue.</summary>
    public Option<FileInfo> CatalogueOption { get; } = new("--catalogue") { Description = "Star catalogue CSV.", DefaultValueFactory = _ => new FileInfo(Path.Combine("textures", "catalogue", "stars-mag8.csv")) };

    /// <summary>Gets the sky's --width.</summary>
    public Option<int> SkyWidthOption { get; } = new("--width") { Description = "Sky width in pixels (height is half).", DefaultValueFactory = _ => 4096 };

    /// <summary>Gets the sky's --output.</summary>
    public Option<FileInfo> SkyOutputOption { get; } = new("--output", "-o") { Description = "PNG to write (only a regular file is replaced: never a folder, link, FIFO or device).", DefaultValueFactory = _ => new FileInfo(Path.Combine("textures", "sky.png")), HelpName = "FILE.png" };

    /// <summary>Gets the disc's --width.</summary>
    public Option<int> DiscWidthOption { get; } = new("--width") { Description = "Disc texture width (azimuth) in pixels.", DefaultValueFactory = _ => 1024 };

    /// <summary>Gets the disc's --height.</summary>
    public Option<int> DiscHeightOption { get; } = new("--height") { Description = "Disc texture height (radius) in pixels.", DefaultValueFactory = _ => 256 };

    /// <summary>Gets the disc's --output.</summary>
    public Option<FileInfo> DiscOutputOption { get; } = new("--output", "-o") { Description = "PNG to write (only a regular file is replaced: never a folder, link, FIFO or device).", DefaultValueFactory = _ => new FileInfo(Path.Combine("textures", "disc.png")), HelpName = "FILE.png" };
}
