using System;
using System.IO;
using System.Text;
using System.Text.Json;
using GraviRayTrace.Rendering;

namespace GraviRayTrace.Jobs;

/// <summary>
/// The JSON Schema (draft 2020-12) of a scene file, made from the parameter table and the keys
/// <see cref="SceneFile"/> reads, so that an editor completes and checks scene files with the program's own names,
/// units and ranges. <c>graviray scene schema</c> writes it; <c>controls/scene.schema.json</c> is a copy a
/// test keeps equal to it.
/// </summary>
public static class SceneSchema
{
    /// <summary>The schema, as indented JSON with '\n' line ends.</summary>
    /// <returns>The text.</returns>
    public static string Text()
    {
        using var buffer = new MemoryStream();
        using (var json = new Utf8JsonWriter(buffer, new JsonWriterOptions { Indented = true, NewLine = "\n", Encoder = System.Text.Encodings.Web.JavaScriptEncoder.UnsafeRelaxedJsonEscaping }))
        {
            json.WriteStartObject();
            json.WriteString("$schema", "https://json-schema.org/draft/2020-12/schema");
            json.WriteString("title", "graviray scene file");
            json.WriteString("description", "A camera path as keyframes: each gives time (seconds) or frame, and any of the keys below; numbers are interpolated by monotone cubic curves, other values change at their keyframe. Made by 'graviray scene schema' from the parameter table.");
            json.WriteString("type", "object");
            json.WriteStartArray("required");
            json.WriteStringValue("keyframes");
            json.WriteEndArray();
            json.WriteBoolean("additionalProperties", false);
            json.WriteStartObject("properties");
            json.WriteStartObject("$schema");
            json.WriteString("type", "string");
            json.WriteEndObject();
            json.WriteStartObject("description");
            json.WriteString("type", "string");
            json.WriteString("description", "What the path shows (shown by graviray path).");
            json.WriteEndObject();
            json.WriteStartObject("angles");
            json.WriteString("description", "shortest (the default): viewAngle and cameraTilt move by whole turns to within 180 degrees of the keyframe before; as-given: taken literally.");
            json.WriteStartArray("enum");
            json.WriteStringValue("shortest");
            json.WriteStringValue("as-given");
            json.WriteEndArray();
            json.WriteEndObject();
            json.WriteStartObject("keyframes");
            json.WriteString("type", "array");
            json.WriteNumber("minItems", 1);
            json.WriteStartObject("items");
            json.WriteString("type", "object");
            json.WriteBoolean("additionalProperties", false);
            json.WriteStartObject("properties");
            json.WriteStartObject("time");
            json.WriteString("type", "number");
            json.WriteNumber("minimum", 0);
            json.WriteNumber("maximum", 1e7);
            json.WriteString("description", "Seconds from the start (every keyframe of a file gives time, or every one frame).");
            json.WriteEndObject();
            json.WriteStartObject("frame");
            json.WriteString("type", "integer");
            json.WriteNumber("minimum", 0);
            json.WriteNumber("maximum", 1e7);
            json.WriteString("description", "Frame number from the start.");
            json.WriteEndObject();
            foreach (Parameter p in SceneFile.Keys)
            {
                json.WriteStartObject(p.Key);
                WriteType(json, p);
                json.WriteString("description", p.Help + (p.Unit.Length > 0 ? $" [{p.Unit}; {p.Range}]" : $" [{p.Range}]"));
                json.WriteEndObject();
            }

            json.WriteEndObject();
            json.WriteStartArray("oneOf");
            foreach (string key in new[] { "time", "frame" })
            {
                json.WriteStartObject();
                json.WriteStartArray("required");
                json.WriteStringValue(key);
                json.WriteEndArray();
                json.WriteEndObject();
            }

            json.WriteEndArray();
            json.WriteEndObject();
            json.WriteEndObject();
            json.WriteEndObject();
            json.WriteEndObject();
        }

        return Encoding.UTF8.GetString(buffer.ToArray()) + "\n";
    }

    /// <summary>The value's JSON type: true or false for a switch, a number, a number or the word for the default, or text.</summary>
    private static void WriteType(Utf8JsonWriter json, Parameter p)
    {
        Type type = p.ValueType;
        if (type == typeof(bool))
        {
            json.WriteString("type", "boolean");
            return;
        }

        if (type == typeof(double))
        {
            json.WriteString("type", "number");
            return;
        }

        if (type == typeof(double?))
        {
            // A word stands for the default where the scene file reads it (tolerance: auto); else a number only.
            string word = p.DefaultText();
            if (p.TryApply(new ParameterValues(), word) is null)
            {
                json.WriteStartArray("anyOf");
                json.WriteStartObject();
                json.WriteString("type", "number");
                json.WriteEndObject();
                json.WriteStartObject();
                json.WriteString("const", word);
                json.WriteEndObject();
                json.WriteEndArray();
            }
            else
            {
                json.WriteString("type", "number");
            }

            return;
        }

        json.WriteString("type", "string");
    }
}
