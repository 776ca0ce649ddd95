#include "wetgran/analysis/option_sets.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>


namespace wetgran::analysis {

using nlohmann::json;

std::vector<RunDigest> choose_option_set(const std::vector<RunDigest>& runs, bool mix, OptionChoice& choice) {
  return choose_set_by(runs, [](const RunDigest& d) { return d.protocol; }, mix, choice);
}

std::string left_out_warning(const OptionChoice& c, const std::string& member) {
  return std::to_string(c.left_out) + " runs of " + std::to_string(c.others.size()) +
         " other sets of protocol options left out (" + member +
         "): choose a set with the run filters, or pool them with mix_options";
}

namespace {

// A set of protocol options (canonical JSON, empty when unknown) as its values: an object, or null.
document::Field<OptionSetCount> options_field() {
  using O = OptionSetCount;
  return document::custom<O>(
      "options", "the set's values; null when no run's options are known",
      [] { return document::detail::nullable({{"type", "object"}}); },
      [](const O& o) { return o.options.empty() ? json(nullptr) : json::parse(o.options); },
      [](O& o, const json& j, const std::string& path) {
        if (!document::detail::member(j, "options", path).is_null())
          o.options = document::detail::object(j, "options", path).dump();
      });
}

// "taken": the values of the set pooled; null when mixed or when no run's options are known.
document::Field<OptionChoice> taken_field() {
  using C = OptionChoice;
  return document::custom<C>(
      "taken", "the values of the set pooled; null when mixed or when no run's options are known",
      [] { return document::detail::nullable({{"type", "object"}}); },
      [](const C& c) { return c.mixed || c.options.empty() ? json(nullptr) : json::parse(c.options); },
      [](C& c, const json& j, const std::string& path) {
        if (!document::detail::member(j, "taken", path).is_null())
          c.options = document::detail::object(j, "taken", path).dump();
      });
}

}  // namespace

const document::Table<OptionSetCount>& document_table(document::Tag<OptionSetCount>) {
  static const document::Table<OptionSetCount> t{
      "", "a set of protocol options left out", {options_field(), document::field("runs", &OptionSetCount::runs, "", "its runs")}};
  return t;
}

const document::Table<OptionChoice>& document_table(document::Tag<OptionChoice>) {
  using C = OptionChoice;
  using document::field;
  static const document::Table<C> t{
      "OptionChoice",
      "which set of protocol options an analysis pooled and which it left out (docs/analysis.md)",
      {field("mixed", &C::mixed, "", "every set pooled (mix_options)"), taken_field(),
       field("left_out", &C::left_out, "", "runs of the other sets"),
       field("other_sets", &C::others, "", "the sets left out, most runs first")}};
  return t;
}

json to_json(const OptionChoice& c) { return document::write(c); }

OptionChoice option_choice_from_json(const json& j, const std::string& path) {
  return document::read<OptionChoice>(j, path);
}

}  // namespace wetgran::analysis
