#include "wetgran/cli/parameter_options.h"

#include <algorithm>

#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::cli {
namespace {

std::string default_text(const Parameter& p) {
  if (p.required()) return "required";
  const auto& d = p.default_value;
  return "default " + (d.is_number_float() ? format_number(d.get<double>()) : d.is_string() ? d.get<std::string>() : d.dump());
}

std::string help_of(const Parameter& p) {
  return p.meaning + " (" + (p.unit.empty() ? "" : p.unit + "; ") + default_text(p) + "; allowed " + p.allowed() + ")";
}

bool switch_on(const Parameter& p) { return p.default_value.is_boolean() && p.default_value.get<bool>(); }

}  // namespace

ParameterOptions::ParameterOptions(CLI::App& app, const std::vector<Parameter>& table, const std::string& group,
                                   const std::vector<std::string>& skip, bool required_options) {
  entries_.reserve(table.size());
  for (const auto& p : table) {
    if (std::find(skip.begin(), skip.end(), p.name) != skip.end()) continue;
    Entry& e = entries_.emplace_back(Entry{&p, nullptr, {}, false});
    if (p.type == ParameterType::Boolean) {
      const std::string flag = switch_on(p) ? "--no-" + p.cli_flag().substr(2) : p.cli_flag();
      e.option = app.add_flag(flag, e.flag, (switch_on(p) ? "switch off (default on): " : "") + p.meaning);
    } else {
      e.option = app.add_option(p.cli_flag(), e.text, help_of(p));
      e.option->type_name(p.type == ParameterType::Number ? "NUMBER" : p.type == ParameterType::Integer ? "INT" : "NAME");
      // A parameter of one protocol is required only by that protocol: the reader checks it.
      if (required_options && p.required() && p.protocol.empty()) e.option->required();
    }
    e.option->group(group);
  }
}

nlohmann::json ParameterOptions::given() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) {
    if (e.option->count() == 0) continue;
    const Parameter& p = *e.parameter;
    j[p.name] = p.type == ParameterType::Boolean ? nlohmann::json(!switch_on(p)) : p.parse_text(e.text);
  }
  return j;
}

CLI::Option* add_preset_option(CLI::App& app, std::string& name, const std::string& group) {
  std::string names;
  for (const auto& p : protocol_presets())
    names += (names.empty() ? "" : ", ") + p.name + (p.alias_of.empty() ? "" : " (= " + p.alias_of + ")");
  const ProtocolPreset& first = *find_preset(protocol_presets().front().name);
  std::string sets;
  for (const auto& v : first.values) sets += (sets.empty() ? "" : ", ") + run_parameter(v.first).cli_flag();
  return app
      .add_option(std::string("--") + kPresetParameter, name,
                  "a named run length of protocol " + preset_protocol(first) + ": sets " + sets + " from " +
                      run_parameter("L").cli_flag() +
                      ", which must then be absent (docs/result-format.md, Presets; one of " + names + ")")
      ->type_name("NAME")
      ->group(group);
}

std::string option_for_field(const std::vector<Parameter>& table, const std::string& field) {
  if (field == kPresetParameter) return std::string("--") + kPresetParameter;
  const Parameter* p = find_parameter(table, field);
  if (!p) return {};
  if (p->type == ParameterType::Boolean && switch_on(*p)) return "--no-" + p->cli_flag().substr(2);
  return p->cli_flag();
}

std::string untyped_value_note(const nlohmann::json& request, const std::string& field) {
  if (!request.is_object() || request.contains(field)) return {};
  const std::string preset = preset_setting(request, field);
  if (!preset.empty()) return "not given: set by preset '" + preset + "'; drop the preset and give it to change it";
  const auto& table = run_parameters();
  const auto it = std::find_if(table.begin(), table.end(), [&](const Parameter& p) { return p.name == field; });
  if (it != table.end() && it->required()) return kRequiredValueNote;
  return kDefaultedValueNote;
}

}  // namespace wetgran::cli
