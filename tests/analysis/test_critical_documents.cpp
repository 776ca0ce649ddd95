// The documents of the critical-force bracket and study plan (critical_documents.h). documents/
// critical_study.json holds the estimates and actions a daemon stored in its critical-force studies' progress
// while their serialisers built the JSON field by field: each reads back through its table to the same bytes
// and its schema declares every field it holds; estimates and actions computed again have the stored forms;
// a malformed one's error names its JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "wetgran/analysis/critical_documents.h"
#include "wetgran/validation_error.h"

namespace wa = wetgran::analysis;
namespace doc = wetgran::document;
using nlohmann::json;

namespace {

json stored(const std::string& kind) {
  std::ifstream in(std::string(WETGRAN_ANALYSIS_DOCUMENTS) + "/critical_study.json");
  if (!in) throw std::runtime_error("cannot open stored documents critical_study.json");
  return json::parse(in).at(kind);
}

template <class T>
std::string refusal(const json& d, const std::string& path = "") {
  try {
    doc::read<T>(d, path);
  } catch (const wetgran::ValidationError& e) {
    return e.field() + ": " + e.detail();
  }
  return "(accepted)";
}

template <class T>
void expect_round_trips(const json& cases) {
  const json schema = doc::json_schema<T>();
  for (const auto& d : cases) {
    EXPECT_EQ(doc::write(doc::read<T>(d)).dump(), d.dump());
    for (const auto& [k, v] : d.items()) EXPECT_TRUE(schema["properties"].contains(k)) << k;
  }
}

std::set<std::string> keys(const json& d) {
  std::set<std::string> out;
  for (const auto& [k, v] : d.items()) out.insert(k);
  return out;
}

wa::CriticalHeldRun held(double force, std::uint64_t seed, bool arrested) {
  wa::CriticalHeldRun r;
  r.id = "run-" + std::to_string(seed);
  r.force = force;
  r.seed = seed;
  r.hold = 40;
  r.finished = r.ok = true;
  r.arrested = arrested;
  r.arrest_time = arrested ? 10 : std::nan("");
  return r;
}

}  // namespace

TEST(CriticalDocuments, StoredEstimatesAndActionsRoundTripThroughTheirTables) {
  const json estimates = stored("estimates"), actions = stored("actions");
  ASSERT_GE(estimates.size(), 2u);
  ASSERT_GE(actions.size(), 3u);
  expect_round_trips<wa::CriticalEstimate>(estimates);
  expect_round_trips<wa::CriticalAction>(actions);
  // The stored forms: with and without a bracket, and every kind of action.
  std::set<std::string> kinds;
  for (const auto& a : actions) kinds.insert(a["action"].get<std::string>());
  EXPECT_EQ(kinds, (std::set<std::string>{"ramp", "hold", "extend"}));
  std::set<bool> defined;
  for (const auto& e : estimates) defined.insert(e["defined"].get<bool>());
  EXPECT_EQ(defined, (std::set<bool>{false, true}));
}

TEST(CriticalDocuments, ComputedEstimatesAndActionsHaveTheStoredForms) {
  const std::vector<wa::CriticalHeldRun> runs = {held(0.05, 1, true), held(0.05, 2, true), held(0.1, 1, false),
                                                 held(0.1, 2, false)};
  const wa::CriticalEstimate e = wa::held_estimate(runs, wa::held_forces_at(runs, 40, 20), 40, 20);
  ASSERT_TRUE(e.defined);
  const json with = wa::to_json(e);
  EXPECT_EQ(keys(with), keys(stored("estimates")[1]));
  EXPECT_DOUBLE_EQ(with["F_c"].get<double>(), 0.075);
  EXPECT_FALSE(with.contains("note"));
  EXPECT_FALSE(with.contains("seed_err"));  // F_c_err holds it
  const std::vector<wa::CriticalHeldRun> flowing = {held(0.1, 1, false)};
  const json without = wa::to_json(wa::held_estimate(flowing, wa::held_forces_at(flowing, 40, 20), 40, 20));
  EXPECT_EQ(keys(without), (std::set<std::string>{"defined", "hold", "note"}));
  EXPECT_EQ(keys(without), keys(stored("estimates")[0]));

  const json ramp = wa::to_json(wa::range_ramp_action(0.2, 1, 3.5));
  EXPECT_EQ(ramp, json({{"action", "ramp"}, {"seed", 1}, {"expected_cpu", 3.5}, {"reason", ramp["reason"]}}));
  wa::CriticalAction extend;
  extend.kind = wa::CriticalActionKind::Extend;
  extend.parent = "abc";
  extend.expected_cpu = std::nan("");
  const json x = wa::to_json(extend);
  EXPECT_EQ(x["parent"], "abc");
  EXPECT_EQ(x["expected_cpu"], nullptr);  // not finite
  EXPECT_EQ(keys(x), (std::set<std::string>{"action", "force", "seed", "hold", "parent", "expected_cpu", "reason"}));
  EXPECT_EQ(doc::read<wa::CriticalAction>(x).kind, wa::CriticalActionKind::Extend);
  EXPECT_TRUE(std::isnan(doc::read<wa::CriticalAction>(x).expected_cpu));
}

TEST(CriticalDocuments, MalformedEstimatesAndActionsNameTheJsonPath) {
  json a = stored("actions")[0];
  a["action"] = "jump";
  EXPECT_EQ(refusal<wa::CriticalAction>(a, "progress.decisions[0]"),
            "progress.decisions[0].action: must be \"ramp\", \"hold\" or \"extend\", got \"jump\"");
  a = stored("actions")[0];
  a.erase("seed");
  EXPECT_EQ(refusal<wa::CriticalAction>(a), "seed: is missing");
  json e;
  for (const auto& s : stored("estimates"))
    if (s["defined"] == true) e = s;
  e.erase("F_c");
  EXPECT_EQ(refusal<wa::CriticalEstimate>(e, "progress.estimate"), "progress.estimate.F_c: is missing");
  e["lo"] = "low";
  EXPECT_EQ(refusal<wa::CriticalEstimate>(e), "lo: must be a number or null, got string");
  json u = stored("estimates")[0];
  u.erase("note");  // without a bracket the note says why
  EXPECT_EQ(refusal<wa::CriticalEstimate>(u), "note: is missing");
}
