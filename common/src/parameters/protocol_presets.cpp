#include "wetgran/parameters/protocol_presets.h"

#include <cmath>
#include <stdexcept>

#include "wetgran/field_range.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/support/number_text.h"
#include "wetgran/validation_error.h"

// The table names only the fields a row sets (designated initializers); the others keep their defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace wetgran {
namespace {

using nlohmann::json;

PresetValue fixed(double v) { return {v, false}; }
PresetValue per_L(double factor) { return {factor, true}; }

std::vector<ProtocolPreset> make_presets() {
  return {
      {.name = "strain-10",
       .meaning = "the paper's protocol read as strains: shear to strain 10, measure from strain 4, 150 snapshots, "
                  "at every box size",
       .values = {{"strain", fixed(10)}, {"strain_skip", fixed(4)}, {"snapshots", fixed(150)}}},
      {.name = "strain-10L",
       .meaning = "the paper's protocol read as strains per box side: shear to strain 10 L, measure from strain "
                  "4 L, 150 snapshots (L in D)",
       .values = {{"strain", per_L(10)}, {"strain_skip", per_L(4)}, {"snapshots", fixed(150)}}},
      // Which reading the paper's protocol is (docs/validation.md §1.5) is decided here, in this line alone.
      {.name = "paper",
       .meaning = "the paper's protocol (\"gamma_t = 10 x L\", measuring from 4 x L, 150 snapshots) in the reading "
                  "this build takes, 10 L with L in D (docs/validation.md 1.5: the text decides; the offsets agree "
                  "in both readings)",
       .alias_of = "strain-10L"},
  };
}

const ProtocolPreset* named(const std::string& name) {
  for (const auto& p : protocol_presets())
    if (p.name == name) return &p;
  return nullptr;
}

// '"strain-10", "strain-10L", "paper"': the allowed values of `preset` in errors.
std::string names_text() {
  std::string out;
  for (const auto& p : protocol_presets()) out += (out.empty() ? "\"" : ", \"") + p.name + "\"";
  return out;
}

// "strain, strain_skip, snapshots": what a preset sets.
std::string set_names(const ProtocolPreset& p) {
  std::string out;
  for (const auto& v : p.values) out += (out.empty() ? "" : ", ") + v.first;
  return out;
}


}  // namespace

std::string PresetValue::formula() const { return format_number(factor) + (times_L ? " L" : ""); }

const std::vector<ProtocolPreset>& protocol_presets() {
  static const std::vector<ProtocolPreset> table = make_presets();
  return table;
}

const ProtocolPreset* find_preset(const std::string& name) {
  std::string at = name;
  for (std::size_t hops = 0; hops <= protocol_presets().size(); ++hops) {
    const ProtocolPreset* p = named(at);
    if (!p || p->alias_of.empty()) return p;
    at = p->alias_of;
  }
  throw std::logic_error("the preset aliases form a cycle through '" + name + "'");
}

std::string preset_protocol(const ProtocolPreset& preset) {
  for (const auto& v : preset.values)
    if (const std::string& p = run_parameter(v.first).protocol; !p.empty()) return p;
  return {};
}

json preset_values(const ProtocolPreset& preset, double L) {
  json out = json::object();
  for (const auto& [field, value] : preset.values) {
    const double v = value.at(L);
    out[field] = run_parameter(field).type == ParameterType::Integer ? json(std::llround(v)) : json(v);
  }
  return out;
}

const ProtocolPreset* requested_preset(const json& request) {
  if (!request.is_object()) return nullptr;
  const auto it = request.find(kPresetParameter);
  if (it == request.end()) return nullptr;
  if (!it->is_string())
    throw ValidationError(kPresetParameter, std::string("must be the name of a preset, got ") + it->type_name(),
                          names_text());
  const std::string name = it->get<std::string>();
  const ProtocolPreset* preset = find_preset(name);
  if (!preset)
    throw ValidationError(kPresetParameter,
                          "unknown preset " + support::shown_json(*it) + ": give one of the allowed names, or leave preset out and "
                          "give the run length yourself",
                          names_text());
  const std::string protocol = run_parameter("protocol").take(request).get<std::string>();
  const std::string own = preset_protocol(*preset);
  if (!own.empty() && protocol != own)
    throw ValidationError(kPresetParameter,
                          "presets are for protocol " + own + " (preset '" + name + "' sets " + set_names(*preset) +
                              "); leave preset out of a protocol " + protocol + " run",
                          "absent for protocol " + protocol);
  for (const auto& [field, value] : preset->values)
    if (request.contains(field))
      throw ValidationError(field,
                            "preset '" + name + "' sets " + field + "; leave " + field + " out or drop the preset",
                            "absent with preset '" + name + "' (which sets it to " + value.formula() + ")");
  return preset;
}

json expand_preset(const json& request) {
  const ProtocolPreset* preset = requested_preset(request);
  if (!preset) return request;
  const double L = run_parameter("L").take(request).get<double>();
  json out = request;
  out.erase(kPresetParameter);
  out.update(preset_values(*preset, L));
  return out;
}

std::string preset_setting(const json& request, const std::string& field) {
  if (!request.is_object() || request.contains(field)) return {};
  const auto it = request.find(kPresetParameter);
  if (it == request.end() || !it->is_string()) return {};
  const ProtocolPreset* preset = find_preset(it->get<std::string>());
  if (!preset) return {};
  for (const auto& v : preset->values)
    if (v.first == field) return it->get<std::string>();
  return {};
}

json describe_presets() {
  json out = json::array();
  for (const auto& p : protocol_presets()) {
    const ProtocolPreset& target = *find_preset(p.name);
    json sets = json::object();
    for (const auto& [field, value] : target.values)
      sets[field] = {{"formula", value.formula()}, {"factor", value.factor}, {"times_L", value.times_L}};
    out.push_back({{"name", p.name},
                   {"meaning", p.meaning},
                   {"alias_of", p.alias_of.empty() ? json(nullptr) : json(p.alias_of)},
                   {"protocol", preset_protocol(target)},
                   {"sets", sets}});
  }
  return out;
}

json preset_json_schema() {
  json names = json::array();
  for (const auto& p : protocol_presets()) names.push_back(p.name);
  const ProtocolPreset& first = *find_preset(protocol_presets().front().name);
  return {{"type", "string"},
          {"enum", names},
          {"description", "a protocol preset: sets " + set_names(first) + " from the run's L, which must then be "
                          "absent (docs/result-format.md, Presets; GET /v1/defaults); not part of the run's identity; "
                          "protocol " + preset_protocol(first) + " only"}};
}

std::string presets_markdown_table() {
  std::string out = "| preset | sets | meaning |\n| --- | --- | --- |\n";
  for (const auto& p : protocol_presets()) {
    std::string sets = p.alias_of.empty() ? "" : "alias of `" + p.alias_of + "`: ";
    bool first = true;
    for (const auto& [field, value] : find_preset(p.name)->values) {
      sets += (first ? "" : ", ") + ("`" + field + "` = " + value.formula());
      first = false;
    }
    out += "| `" + p.name + "` | " + sets + " | " + p.meaning + " |\n";
  }
  return out;
}

}  // namespace wetgran
