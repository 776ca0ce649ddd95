// A parameter that crosses a boundary (a JSON request, a query string, a command line): its name, type,
// default, allowed range, unit and one-line meaning. The tables of them are run_parameters.h (what to
// simulate) and analysis_options.h (how to analyse). Every reader, writer, option list, schema and error
// text takes these facts from a table, never from a copy.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/field_range.h"
#include "wetgran/validation_error.h"

namespace wetgran {

enum class ParameterType { Number, Integer, Boolean, Choice };

std::string to_string(ParameterType t);  // "number", "integer", "boolean", "string"

struct Parameter {
  std::string name;  // JSON key and query name; the command-line option is cli_flag()
  ParameterType type = ParameterType::Number;
  // The value taken when the parameter is not given; null when it must be given (required()).
  nlohmann::json default_value;
  // Required parameters only: the value a default-constructed C++ object holds and the docs' examples use.
  nlohmann::json example;
  FieldRange range{0, 0};            // Number and Integer
  std::vector<std::string> words;    // Choice: the allowed names; Number: words also accepted ("auto")
  std::string allowed_note;          // replaces allowed() when the range depends on another parameter
  std::string unit;                  // units.h names; empty for a dimensionless number or a name
  std::string meaning;               // one line
  // The protocols the parameter belongs to, space-separated ("shear", "cosine stress"); empty: every protocol
  // (belongs_to, run_parameters.h). A request of one
  // protocol that names a parameter of another is refused (run_spec_from_json).
  std::string protocol;
  // A parameter that only adds to what is recorded, written into a run's parameters (its `params` echo and
  // its identity, spec_hash) only when not at its default: runs that leave it alone keep the identities and
  // results they had before it existed.
  bool omit_at_default = false;

  bool required() const { return default_value.is_null(); }
  // How errors print the allowed values: "[0.05, 0.9]", "integer [1, 100000]", "\"gear5\", \"verlet\"",
  // "\"auto\" or (0, 1]".
  std::string allowed() const;
  // "--shear-rate" for shear_rate.
  std::string cli_flag() const;
  // Checks one JSON value (type, words, range) and returns it in canonical form (-0 read as 0). Throws
  // ValidationError naming the parameter and allowed().
  nlohmann::json read(const nlohmann::json& value) const;
  // A command-line or query-string text as the JSON value it stands for, unchecked ("0.3" -> 0.3, "auto" ->
  // "auto", "1e999" -> inf). Throws ValidationError when the text is not of the type ("abc" for a number).
  nlohmann::json lex(const std::string& text) const;
  // read(lex(text)).
  nlohmann::json parse_text(const std::string& text) const { return read(lex(text)); }
  // The value when given, else the default; read() applied. Throws ValidationError when required and absent.
  nlohmann::json take(const nlohmann::json& object) const;
  // {name, type, default | required, allowed, minimum/maximum (+ open ends), choices, unit, meaning}: the
  // entry of GET /v1/defaults and the source of the OpenAPI schema and the docs' tables.
  nlohmann::json describe() const;
  // The JSON-Schema (OpenAPI 3.1) of the parameter's value.
  nlohmann::json json_schema() const;
};

// The parameter named `name` in `table`, or nullptr.
const Parameter* find_parameter(const std::vector<Parameter>& table, const std::string& name);

// The Markdown table of docs/result-format.md and docs/analysis.md: | name | type | default | allowed | unit |
// meaning |, one row per parameter, in table order.
std::string markdown_table(const std::vector<Parameter>& table);

}  // namespace wetgran
