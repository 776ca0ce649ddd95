#include "wetgran/analysis/option_sets.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/json_read.h"

namespace wetgran::analysis {

namespace jr = json_read;
using nlohmann::json;

std::vector<RunDigest> choose_option_set(const std::vector<RunDigest>& runs, bool mix, OptionChoice& choice) {
  choice = OptionChoice{};
  std::map<std::string, int> count;  // sorted by canonical JSON: the tie-break
  for (const auto& d : runs)
    if (!d.protocol.empty()) ++count[d.protocol];
  std::vector<OptionSetCount> sets;
  for (const auto& [options, n] : count) sets.push_back({options, n});
  std::stable_sort(sets.begin(), sets.end(), [](const auto& a, const auto& b) { return a.runs > b.runs; });
  if (mix || sets.size() < 2) {
    choice.mixed = mix && sets.size() > 1;
    if (!choice.mixed && !sets.empty()) choice.options = sets.front().options;
    return runs;
  }
  choice.options = sets.front().options;
  choice.others.assign(sets.begin() + 1, sets.end());
  for (const auto& s : choice.others) choice.left_out += s.runs;
  std::vector<RunDigest> taken;
  for (const auto& d : runs)
    if (d.protocol == choice.options || d.protocol.empty()) taken.push_back(d);
  return taken;
}

std::string left_out_warning(const OptionChoice& c, const std::string& member) {
  return std::to_string(c.left_out) + " runs of " + std::to_string(c.others.size()) +
         " other sets of protocol options left out (" + member +
         "): choose a set with the run filters, or pool them with mix_options";
}

namespace {

json values_of(const std::string& options) { return options.empty() ? json(nullptr) : json::parse(options); }

}  // namespace

json to_json(const OptionChoice& c) {
  json others = json::array();
  for (const auto& s : c.others) others.push_back({{"options", values_of(s.options)}, {"runs", s.runs}});
  return {{"mixed", c.mixed},
          {"taken", c.mixed ? json(nullptr) : values_of(c.options)},
          {"left_out", c.left_out},
          {"other_sets", std::move(others)}};
}

OptionChoice option_choice_from_json(const json& j, const std::string& path) {
  OptionChoice c;
  c.mixed = jr::boolean(j, "mixed", path);
  const json& taken = jr::member(j, "taken", path);
  if (!taken.is_null()) c.options = jr::object(j, "taken", path).dump();
  c.left_out = jr::integer<int>(j, "left_out", path);
  const json& others = jr::array(j, "other_sets", path);
  for (std::size_t i = 0; i < others.size(); ++i) {
    const std::string at = jr::at(path, "other_sets", i);
    const json& options = jr::member(others[i], "options", at);
    c.others.push_back({options.is_null() ? std::string() : jr::object(others[i], "options", at).dump(),
                        jr::integer<int>(others[i], "runs", at)});
  }
  return c;
}

}  // namespace wetgran::analysis
