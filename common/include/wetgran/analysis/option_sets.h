// Which protocol options an analysis of one (phi, eps, L) pools (docs/analysis.md, Which runs a fit takes).
// A run's option set is its digest's `protocol` (the options besides the point, shear rate and seed that
// change the physics: strain, snapshots, C, alpha, integrator, dt, ...). Runs of different sets measure
// different things, so by default only one set is taken: the one with the most runs; on a tie, the set
// whose canonical JSON sorts first. `mix_options` pools every set instead. A digest whose options are unknown
// (stored before they were recorded) is no set of its own: it goes with the set taken.
#pragma once

#include <algorithm>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "wetgran/analysis/digest.h"

namespace wetgran::analysis {

// One set of protocol options and how many runs (digests, failed ones included) have it.
struct OptionSetCount {
  std::string options;  // canonical JSON object
  int runs = 0;
};

// What an analysis took: the chosen set (or all, when mixed) and the sets it left out.
struct OptionChoice {
  bool mixed = false;                  // every set pooled (mix_options)
  std::string options;                 // the set taken (canonical JSON; empty: none known); unused when mixed
  std::vector<OptionSetCount> others;  // the sets left out (none when mixed), most runs first
  int left_out = 0;                    // runs of the other sets
};

// The digests of the chosen set (all when `mix`), in their order; `choice` says which. `key_of(d)` is a
// digest's set (canonical JSON; empty: unknown, taken with the chosen set). The digests must be of one point.
template <class Digest, class KeyOf>
std::vector<Digest> choose_set_by(const std::vector<Digest>& runs, KeyOf key_of, bool mix, OptionChoice& choice) {
  choice = OptionChoice{};
  std::map<std::string, int> count;  // sorted by canonical JSON: the tie-break
  for (const auto& d : runs)
    if (const std::string k = key_of(d); !k.empty()) ++count[k];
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
  std::vector<Digest> taken;
  for (const auto& d : runs)
    if (const std::string k = key_of(d); k == choice.options || k.empty()) taken.push_back(d);
  return taken;
}

// The shear digests of the chosen set of protocol options (RunDigest::protocol), as choose_set_by.
std::vector<RunDigest> choose_option_set(const std::vector<RunDigest>& runs, bool mix, OptionChoice& choice);

// "N runs of M other sets of protocol options left out (<member>): ...": the warning of an analysis that
// left sets out; `member` names where the document lists them.
std::string left_out_warning(const OptionChoice& c, const std::string& member);

// The tables of the choice's document (wetgran/support/document.h).
const document::Table<OptionSetCount>& document_table(document::Tag<OptionSetCount>);
const document::Table<OptionChoice>& document_table(document::Tag<OptionChoice>);

// The choice as the `options` member of a runs block: {mixed, taken, left_out, other_sets: [{options, runs}]};
// `taken` is the set's values (null when mixed or when no run's options are known).
nlohmann::json to_json(const OptionChoice& c);
// Inverse of to_json(OptionChoice); throws wetgran::ValidationError naming `path` and the member.
OptionChoice option_choice_from_json(const nlohmann::json& j, const std::string& path);

}  // namespace wetgran::analysis
