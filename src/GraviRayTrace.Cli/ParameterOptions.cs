using System;
using System.Collections.Generic;
using System.CommandLine;
using System.CommandLine.Parsing;
using System.Globalization;
using System.Linq;
using GraviRayTrace.Rendering;

namespace GraviRayTrace.Cli;

/// <summary>
/// The CLI side of the parameter table: one option per parameter (flag, aliases, help with unit, range and default,
/// all from <see cref="Parameters"/>), read through the same parser as a control file's <c>key=value</c> lines, with
/// every error naming the flag as the user typed it.
/// </summary>
public sealed class ParameterOptions
{
    private readonly List<(Parameter Parameter, Option Option)> _options = [];

    /// <summary>Creates options for the parameters of a use.</summary>
    /// <param name="use">Which parameters (for example <see cref="ParameterUse.Still"/>).</param>
    /// <param name="defaults">Where the command's defaults come from (their text is shown in help).</param>
    public ParameterOptions(ParameterUse use, ParameterValues? defaults = null)
        : this(Parameters.All.Where(p => (p.Use & use) != 0), defaults)
    {
    }

    /// <summary>Creates options for chosen parameters.</summary>
    /// <param name="parameters">The parameters.</param>
    /// <param name="defaults">Where the command's defaults come from (their text is shown in help).</param>
    public ParameterOptions(IEnumerable<Parameter> parameters, ParameterValues? defaults = null)
    {
        ArgumentNullException.ThrowIfNull(parameters);
        Defaults = defaults ?? new ParameterValues();
        foreach (Parameter p in parameters)
        {
            string description = Describe(p, p.Format(Defaults), null, null, null);
            Option option = p.IsSwitch
                ? new Option<bool>(p.Flag, [.. p.Aliases]) { Description = description }
                : new Option<string?>(p.Flag, [.. p.Aliases]) { Description = description, HelpName = p.ValueName };
            _options.Add((p, option));
        }
    }

    /// <summary>
    /// The option of one parameter for a command that reads the number itself (<c>trace</c>, <c>plot-rays</c>): the
    /// table's flag, aliases, unit, range and help, with the command's own default and, where it differs there, what
    /// the number means in that command.
    /// </summary>
    /// <param name="parameter">The parameter.</param>
    /// <param name="defaultValue">The command's default.</param>
    /// <param name="context">A sentence on what it means in this command (appended to the table's help), or null.</param>
    /// <param name="help">The command's own sentence instead of the table's (where the table's speaks of pictures), or null.</param>
    /// <param name="range">The range instead of the table's (where the command takes fewer forms: a number, not auto), or null.</param>
    /// <returns>A new option.</returns>
    public static Option<double> Number(Parameter parameter, double defaultValue, string? context = null, string? help = null, string? range = null) =>
        new(parameter.Flag, [.. parameter.Aliases])
        {
            Description = Describe(parameter, null, context, help, range),
            DefaultValueFactory = _ => defaultValue,
            HelpName = parameter.ValueName,
        };

    /// <summary><see cref="Number"/> for a parameter the command may leave out (its default in words).</summary>
    /// <param name="parameter">The parameter.</param>
    /// <param name="defaultText">What leaving it out means.</param>
    /// <param name="context">A sentence on what it means in this command, or null.</param>
    /// <returns>A new option.</returns>
    public static Option<double?> OptionalNumber(Parameter parameter, string defaultText, string? context = null) =>
        new(parameter.Flag, [.. parameter.Aliases])
        {
            Description = Describe(parameter, defaultText, context, null, null),
            HelpName = parameter.ValueName,
        };

    /// <summary><see cref="Number"/> for a whole number.</summary>
    /// <param name="parameter">The parameter.</param>
    /// <param name="defaultValue">The command's default.</param>
    /// <param name="help">The command's own sentence instead of the table's, or null.</param>
    /// <returns>A new option.</returns>
    public static Option<int> Whole(Parameter parameter, int defaultValue, string? help = null) =>
        new(parameter.Flag, [.. parameter.Aliases])
        {
            Description = Describe(parameter, null, null, help, null),
            DefaultValueFactory = _ => defaultValue,
            HelpName = parameter.ValueName,
        };

    // The help, the unit and range, and the default where System.CommandLine does not show one (an option without a
    // default value of its own: null here when it has one).
    private static string Describe(Parameter p, string? defaultText, string? context, string? help, string? range) =>
        string.Create(CultureInfo.InvariantCulture,
            $"{help ?? p.Help}{(context is null ? string.Empty : " " + context)} [{(p.Unit.Length > 0 ? p.Unit + "; " : string.Empty)}{range ?? p.Range}{(defaultText is null ? string.Empty : "; default: " + defaultText)}]");

    /// <summary>Gets the defaults the options start from.</summary>
    public ParameterValues Defaults { get; }

    /// <summary>Gets the options, in table order.</summary>
    public IEnumerable<Option> All => _options.Select(o => o.Option);

    /// <summary>The option of a parameter.</summary>
    /// <param name="parameter">The parameter.</param>
    /// <returns>Its option.</returns>
    public Option this[Parameter parameter] => _options.First(o => o.Parameter == parameter).Option;

    /// <summary>Whether the user gave a parameter's flag.</summary>
    /// <param name="parse">The parse.</param>
    /// <param name="parameter">The parameter.</param>
    /// <returns>True when given.</returns>
    public bool WasGiven(ParseResult parse, Parameter parameter)
    {
        ArgumentNullException.ThrowIfNull(parse);
        return parse.GetResult(this[parameter]) is OptionResult { Implicit: false };
    }

    /// <summary>The flag as the user typed it (an alias, say), else the parameter's own flag.</summary>
    /// <param name="parse">The parse.</param>
    /// <param name="parameter">The parameter.</param>
    /// <returns>The flag.</returns>
    public string FlagAsTyped(ParseResult parse, Parameter parameter)
    {
        ArgumentNullException.ThrowIfNull(parse);
        ArgumentNullException.ThrowIfNull(parameter);
        return parse.GetResult(this[parameter]) is OptionResult { IdentifierToken: { } token } ? token.Value : parameter.Flag;
    }

    /// <summary>
    /// Reads every given option into a copy of the defaults (each for its form only; validate the whole with
    /// <see cref="Validate"/>).
    /// </summary>
    /// <param name="parse">The parse.</param>
    /// <returns>The values.</returns>
    /// <exception cref="UsageException">A value is malformed: names the flag as typed.</exception>
    public ParameterValues Read(ParseResult parse)
    {
        ArgumentNullException.ThrowIfNull(parse);
        var values = new ParameterValues { Scene = Defaults.Scene, Render = Defaults.Render };
        foreach ((Parameter p, Option option) in _options)
        {
            if (!WasGiven(parse, p))
            {
                continue;
            }

            string text = option is Option<bool> flag ? (parse.GetValue(flag) ? "true" : "false") : parse.GetValue((Option<string?>)option) ?? string.Empty;
            if (p.TryApply(values, text) is string error)
            {
                throw new UsageException($"{FlagAsTyped(parse, p)}: {error}");
            }
        }

        return values;
    }

    /// <summary>Validates the whole, naming the flag of the parameter at fault as typed.</summary>
    /// <param name="parse">The parse.</param>
    /// <param name="values">The values.</param>
    /// <exception cref="UsageException">The values do not make a frame.</exception>
    public void Validate(ParseResult parse, ParameterValues values)
    {
        if (Parameters.Validate(values) is { } problem)
        {
            string flag = _options.Any(o => o.Parameter == problem.Parameter) ? FlagAsTyped(parse, problem.Parameter) : problem.Parameter.Key;
            throw new UsageException($"{flag}: {problem.Message}");
        }
    }
}
