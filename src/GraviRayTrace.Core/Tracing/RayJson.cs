using System.Buffers;
using System.Globalization;
using System.Text;
using System.Text.Json;

namespace GraviRayTrace.Tracing;

/// <summary>A parsed line of a ray batch: the ray, or what is wrong with the line.</summary>
/// <param name="IdJson">The line's id as raw JSON (string, number or null), echoed back verbatim.</param>
/// <param name="Request">The ray when the line is valid.</param>
/// <param name="Field">The field at fault, when invalid.</param>
/// <param name="Error">The message, when invalid.</param>
/// <param name="Start">The ray's start, built once while validating (valid lines only).</param>
/// <param name="Bounds">The ray's horizon and disc (valid lines only).</param>
public readonly record struct RayLine(string IdJson, RayRequest Request, string? Field, string? Error, RayStart Start = default, TraceBounds Bounds = default)
{
    /// <summary>Gets a value indicating whether the line is a valid ray.</summary>
    public bool IsValid => Error is null;
}

/// <summary>
/// The JSON side of the <c>trace</c> contract: input keys id, spin, distance, inclination, alpha, beta,
/// optional discInner, discOuter, tolerance (unknown keys are ignored); output keys id, outcome, theta,
/// phi, r, crossings, steps, rhsEvaluations, drift, and for errors message and field.
/// </summary>
public static class RayJson
{
    private static readonly JsonWriterOptions s_writerOptions = new() { Indented = false, SkipValidation = false };

    /// <summary>Parses and validates one line.</summary>
    /// <param name="line">The JSON object text.</param>
    /// <param name="settings">Settings used for validation (horizon margin).</param>
    /// <returns>The parsed line.</returns>
    public static RayLine Parse(string line, in TraceSettings settings)
    {
        JsonDocument document;
        try
        {
            document = JsonDocument.Parse(line);
        }
        catch (JsonException e)
        {
            return new RayLine("null", default, "line", "not valid JSON: " + e.Message);
        }

        using (document)
        {
            JsonElement root = document.RootElement;
            if (root.ValueKind != JsonValueKind.Object)
            {
                return new RayLine("null", default, "line", "each line must be a JSON object");
            }

            string id = root.TryGetProperty("id", out JsonElement idElement) ? idElement.GetRawText() : "null";
            string? error = null, field = null;
            double spin = Required(root, "spin", ref field, ref error);
            double distance = Required(root, "distance", ref field, ref error);
            double inclination = Required(root, "inclination", ref field, ref error);
            double alpha = Required(root, "alpha", ref field, ref error);
            double beta = Required(root, "beta", ref field, ref error);
            double? discInner = Optional(root, "discInner", ref field, ref error);
            double? discOuter = Optional(root, "discOuter", ref field, ref error);
            double? tolerance = Optional(root, "tolerance", ref field, ref error);
            if (error is not null)
            {
                return new RayLine(id, default, field, error);
            }

            var request = new RayRequest(spin, distance, inclination, alpha, beta, discInner, discOuter, tolerance);
            (string Field, string Message)? problem = request.Prepare(settings, out RayStart start, out TraceBounds bounds);
            return problem is { } p ? new RayLine(id, request, p.Field, p.Message) : new RayLine(id, request, null, null, start, bounds);
        }
    }

    /// <summary>Formats a traced ray as one JSON line (no newline).</summary>
    /// <param name="idJson">The id as raw JSON.</param>
    /// <param name="result">The result.</param>
    /// <returns>The JSON text.</returns>
    public static string FormatResult(string idJson, in RayResult result)
    {
        var buffer = new ArrayBufferWriter<byte>(256);
        using (var writer = new Utf8JsonWriter(buffer, s_writerOptions))
        {
            writer.WriteStartObject();
            writer.WritePropertyName("id");
            writer.WriteRawValue(idJson);
            writer.WriteString("outcome", OutcomeName(result.Outcome));
            WriteNumberOrNull(writer, "theta", result.Theta);
            WriteNumberOrNull(writer, "phi", result.Phi);
            WriteNumberOrNull(writer, "r", result.R);
            writer.WriteNumber("crossings", result.Crossings);
            writer.WriteNumber("steps", result.Steps);
            writer.WriteNumber("rhsEvaluations", result.RhsEvaluations);
            writer.WriteNumber("drift", result.Drift);
            if (result.Outcome == RayOutcome.Undetermined)
            {
                writer.WriteString("reason", result.Reason == UndeterminedReason.StepBudget ? "step budget exhausted" : "step size underflow");
            }

            writer.WriteEndObject();
        }

        return Encoding.UTF8.GetString(buffer.WrittenSpan);
    }

    /// <summary>Formats an invalid line as one JSON line (no newline).</summary>
    /// <param name="idJson">The id as raw JSON.</param>
    /// <param name="field">The field at fault.</param>
    /// <param name="message">What is wrong.</param>
    /// <param name="lineNumber">The 1-based line number in the batch, or 0 for a single ray.</param>
    /// <returns>The JSON text.</returns>
    public static string FormatError(string idJson, string? field, string message, int lineNumber)
    {
        var buffer = new ArrayBufferWriter<byte>(256);
        using (var writer = new Utf8JsonWriter(buffer, s_writerOptions))
        {
            writer.WriteStartObject();
            writer.WritePropertyName("id");
            writer.WriteRawValue(idJson);
            writer.WriteString("outcome", "error");
            writer.WriteString("message", message);
            if (field is not null)
            {
                writer.WriteString("field", field);
            }

            if (lineNumber > 0)
            {
                writer.WriteNumber("line", lineNumber);
            }

            writer.WriteEndObject();
        }

        return Encoding.UTF8.GetString(buffer.WrittenSpan);
    }

    /// <summary>The contract's name of an outcome.</summary>
    /// <param name="outcome">The outcome.</param>
    /// <returns>horizon, escaped, disc or undetermined.</returns>
    public static string OutcomeName(RayOutcome outcome) => outcome switch
    {
        RayOutcome.Horizon => "horizon",
        RayOutcome.Escaped => "escaped",
        RayOutcome.Disc => "disc",
        _ => "undetermined",
    };

    private static void WriteNumberOrNull(Utf8JsonWriter writer, string name, double value)
    {
        if (double.IsFinite(value))
        {
            writer.WriteNumber(name, value);
        }
        else
        {
            writer.WriteNull(name);
        }
    }

    private static double Required(JsonElement root, string name, ref string? field, ref string? error)
    {
        double? value = Optional(root, name, ref field, ref error);
        if (value is null && error is null)
        {
            field = name;
            error = $"missing key '{name}'";
        }

        return value ?? double.NaN;
    }

    private static double? Optional(JsonElement root, string name, ref string? field, ref string? error)
    {
        if (!root.TryGetProperty(name, out JsonElement element) || element.ValueKind == JsonValueKind.Null)
        {
            return null;
        }

        if (element.ValueKind != JsonValueKind.Number || !element.TryGetDouble(out double value) || !double.IsFinite(value))
        {
            if (error is null)
            {
                field = name;
                error = string.Create(CultureInfo.InvariantCulture, $"'{name}' must be a finite number, not {element.GetRawText()}");
            }

            return null;
        }

        return value;
    }
}
