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
            string description = string.Create(CultureInfo.InvariantCulture,
                $"{p.Help} [{(p.Unit.Length > 0 ? p.Unit + "; " : string.Empty)}{p.Range}; default: {p.Format(Defaults)}]");
            Option option = p.IsSwitch
                ? new Option<bool>(p.Flag, [.. p.Aliases]) { Description = description }
                : new Option<string?>(p.Flag, [.. p.Aliases]) { Description = description, HelpName = p.ValueName };
            _options.Add((p, option));
        }
    }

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
