// Command-line options made from a parameter table (parameters/parameter.h): one option per parameter,
// named cli_flag() (--shear-rate for shear_rate), its help the table's meaning, unit and default. Numbers,
// integers and names take a value; a boolean is a switch: --no-NAME when it defaults to true, --NAME when it
// defaults to false. wgsim and wgclient use it, so their options are the table's.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "wetgran/parameters/parameter.h"

namespace wetgran::cli {

class ParameterOptions {
 public:
  // Adds the options of `table` except those named in `skip` to `app`, in `group` of the help. With
  // `required_options`, a required parameter's option is required by the command line too (one of every
  // protocol; a protocol's own required parameters are left to the reader).
  ParameterOptions(CLI::App& app, const std::vector<Parameter>& table, const std::string& group,
                   const std::vector<std::string>& skip = {}, bool required_options = false);
  ParameterOptions(const ParameterOptions&) = delete;
  ParameterOptions& operator=(const ParameterOptions&) = delete;

  // The options given, as a JSON object of parameter values, each checked against its type and range (the
  // checks that depend on several parameters are the reader's, as for a JSON request). Throws
  // ValidationError naming the parameter.
  nlohmann::json given() const;

 private:
  struct Entry {
    const Parameter* parameter;
    CLI::Option* option;
    std::string text;  // numbers, integers, names
    bool flag = false;  // booleans
  };
  std::vector<Entry> entries_;  // reserved up front: CLI11 keeps pointers into it
};

// --preset NAME: a protocol preset (parameters/protocol_presets.h), its help the presets' names and what they
// set. `name` receives the text, which the reader of the request checks (as for a JSON request).
CLI::Option* add_preset_option(CLI::App& app, std::string& name, const std::string& group);

// "--shear-rate" for a ValidationError's field when it is a parameter of `table` (or the preset: "--preset"),
// else empty: the option a command-line user must change.
std::string option_for_field(const std::vector<Parameter>& table, const std::string& field);

// Said after a range error in a value the user did not give (wgsim, wgclient): otherwise the error reads as a
// mystery.
inline constexpr const char* kDefaultedValueNote = "not given: the value is its default; give it to change it";
// Said after the error of a required parameter (no default) that the user did not give.
inline constexpr const char* kRequiredValueNote = "not given: it has no default; give it";
// The note for an error in run parameter `field` of `request` (as sent, before its preset is expanded): empty
// when the request gives the field; the preset that set it; kRequiredValueNote when the parameter has no
// default; else kDefaultedValueNote.
std::string untyped_value_note(const nlohmann::json& request, const std::string& field);

}  // namespace wetgran::cli
