// The protocol presets: the one table of named run lengths of a shear run (strain, strain_skip, snapshots),
// each value a number or a multiple of the run's box side L. A request names one as the parameter `preset`
// (POST /v1/runs, POST /v1/sweeps, wgsim --preset, wgclient submit|sweep --preset); expand_preset replaces it
// by its values before the run parameters are read, so a run's identity is the values, never the name.
// run_spec_from_json, GET /v1/defaults, the OpenAPI schema, the command-line options and the table in
// docs/result-format.md (Presets) all read it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace wetgran {

// The request key (and, as --preset, the command-line option) that names a preset.
inline constexpr const char* kPresetParameter = "preset";

// The value a preset gives a run parameter: `factor`, times the run's L when `times_L`.
struct PresetValue {
  double factor = 0;
  bool times_L = false;
  double at(double L) const { return times_L ? factor * L : factor; }
  std::string formula() const;  // "150", "10 L"
};

struct ProtocolPreset {
  std::string name;
  std::string meaning;  // one sentence
  // The preset this name stands for; empty: the preset's own `values` below.
  std::string alias_of;
  std::vector<std::pair<std::string, PresetValue>> values;  // run parameter -> its value, in table order
};

// Every preset, in table order.
const std::vector<ProtocolPreset>& protocol_presets();
// The preset named `name` with its values (an alias resolved to its target); nullptr when there is none.
const ProtocolPreset* find_preset(const std::string& name);
// The protocol a preset's values belong to ("shear"): a request of another protocol cannot take it.
std::string preset_protocol(const ProtocolPreset& preset);
// The values of `preset` at box side L, as the run parameters' JSON (snapshots an integer).
nlohmann::json preset_values(const ProtocolPreset& preset, double L);

// The preset a request names (an alias resolved), after the checks that do not depend on L; nullptr when the
// request names none. Throws ValidationError: `preset` not a string or not a preset's name (the names are the
// allowed values), a request of a protocol the preset is not for, or one that gives a parameter the preset
// sets (the error names that parameter). A sweep makes these checks once, before its grid.
const ProtocolPreset* requested_preset(const nlohmann::json& request);
// The request (a JSON object) with `preset` replaced by the preset's values at the request's L (given or
// default): what run_spec_from_json reads. A request without `preset` is returned unchanged. Throws as
// requested_preset, and ValidationError for an L out of range.
nlohmann::json expand_preset(const nlohmann::json& request);
// The name of the preset that set run parameter `field` in `request` (as given, before expand_preset), or
// empty: said next to an error in a value the user did not type.
std::string preset_setting(const nlohmann::json& request, const std::string& field);

// GET /v1/defaults' "presets": [{name, meaning, alias_of (null for none), protocol, sets: {parameter:
// {formula, factor, times_L}}}], an alias with its target's values.
nlohmann::json describe_presets();
// The JSON-Schema (OpenAPI 3.1) of `preset`: a string, one of the names.
nlohmann::json preset_json_schema();
// The Markdown table of docs/result-format.md, Presets: | preset | strain | strain_skip | snapshots |
// meaning |, an alias's row naming its target.
std::string presets_markdown_table();

}  // namespace wetgran
