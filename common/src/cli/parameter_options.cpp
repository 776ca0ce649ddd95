#include "wetgran/cli/parameter_options.h"

#include <algorithm>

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

std::string option_for_field(const std::vector<Parameter>& table, const std::string& field) {
  const Parameter* p = find_parameter(table, field);
  if (!p) return {};
  if (p->type == ParameterType::Boolean && switch_on(*p)) return "--no-" + p->cli_flag().substr(2);
  return p->cli_flag();
}

}  // namespace wetgran::cli
