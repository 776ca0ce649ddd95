// Which protocol options an analysis of one (phi, eps, L) pools (docs/analysis.md, Which runs a fit takes).
// A run's option set is its digest's `protocol` (the options besides the point, shear rate and seed that
// change the physics: strain, snapshots, C, alpha, integrator, dt, ...). Runs of different sets measure
// different things, so by default only one set is taken: the one with the most runs; on a tie, the set
// whose canonical JSON sorts first. `mix_options` pools every set instead. A digest whose options are unknown
// (stored before they were recorded) is no set of its own: it goes with the set taken.
#pragma once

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

// The digests of the chosen set (all when `mix`), in their order; `choice` says which. The digests must be
// of one point.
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
