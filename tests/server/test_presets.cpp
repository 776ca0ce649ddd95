// Protocol presets through a real daemon (queue only, nothing computed): a run by preset is the run of the
// same values given by hand (deduplicated), a sweep expands the preset at each L of its grid and echoes its
// name, the refusals name the field and the allowed values, and GET /v1/defaults and the OpenAPI document list
// the presets.
#include <gtest/gtest.h>

#include <set>

#include "test_support.h"
#include "wetgran/parameters/protocol_presets.h"

using namespace wgtest;

namespace {

const nlohmann::json kPresetPoint = {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}};

nlohmann::json with(nlohmann::json j, const nlohmann::json& more) {
  j.update(more);
  return j;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Presets, ARunByPresetIsTheRunOfItsValues) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto a = c.post_json("/v1/runs", with(kPresetPoint, {{"L", 20}, {"preset", "strain-10L"}}));
  ASSERT_EQ(a.status, 202) << a.body;
  const auto params = a.json()["params"];
  EXPECT_EQ(params["strain"], 200.0);
  EXPECT_EQ(params["strain_skip"], 80.0);
  EXPECT_EQ(params["snapshots"], 150);
  EXPECT_FALSE(params.contains("preset")) << "the name is not part of the run's identity";
  auto b = c.post_json("/v1/runs", with(kPresetPoint, {{"L", 20}, {"strain", 200}, {"strain_skip", 80}, {"snapshots", 150}}));
  ASSERT_EQ(b.status, 200) << b.body;
  EXPECT_EQ(b.json()["deduplicated"], true);
  EXPECT_EQ(b.json()["id"], a.json()["id"]);
  // At L = 10 the same preset is another run.
  auto ten = c.post_json("/v1/runs", with(kPresetPoint, {{"L", 10}, {"preset", "strain-10L"}}));
  ASSERT_EQ(ten.status, 202) << ten.body;
  EXPECT_EQ(ten.json()["params"]["strain"], 100.0);
  EXPECT_NE(ten.json()["id"], a.json()["id"]);
  // The alias is the run of the preset it names.
  const std::string target = wetgran::find_preset("paper")->name;
  auto by_target = c.post_json("/v1/runs", with(kPresetPoint, {{"L", 10}, {"preset", target}}));
  auto paper = c.post_json("/v1/runs", with(kPresetPoint, {{"L", 10}, {"preset", "paper"}}));
  ASSERT_EQ(paper.status, 200) << paper.body;
  EXPECT_EQ(paper.json()["deduplicated"], true);
  EXPECT_EQ(paper.json()["id"], by_target.json()["id"]);
}

TEST(Presets, RefusalsNameTheFieldAndTheAllowedValues) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", with(kPresetPoint, {{"preset", "strain10"}}));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "preset");
  EXPECT_EQ(r.json()["allowed"], "\"strain-10\", \"strain-10L\", \"paper\"");
  EXPECT_TRUE(has(r.json()["detail"], "unknown preset \"strain10\"")) << r.body;

  r = c.post_json("/v1/runs", with(kPresetPoint, {{"preset", "paper"}, {"strain", 10}}));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "strain");
  EXPECT_TRUE(has(r.json()["detail"], "preset 'paper' sets strain")) << r.body;
  EXPECT_TRUE(has(r.json()["detail"], "leave strain out or drop the preset")) << r.body;

  r = c.post_json("/v1/runs", {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"force_amplitude", 0.01},
                               {"preset", "paper"}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "preset");
  EXPECT_TRUE(has(r.json()["detail"], "presets are for protocol shear")) << r.body;

  // A sweep refuses a bad preset once, not as an error of its first grid run.
  r = c.post_json("/v1/sweeps", with(kPresetPoint, {{"L", {10, 20}}, {"preset", "strain10"}}));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "preset");
  EXPECT_FALSE(has(r.json()["detail"], "grid run")) << r.body;
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 0u) << "nothing stored from refused requests";
}

TEST(Presets, ASweepExpandsThePresetAtEachL) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/sweeps", with(kPresetPoint, {{"L", {10, 20}}, {"seeds", 2}, {"preset", "strain-10L"}}));
  ASSERT_EQ(r.status, 202) << r.body;
  const auto sweep = r.json();
  EXPECT_EQ(sweep["request"]["preset"], "strain-10L") << "the sweep echoes the preset it was asked with";
  ASSERT_EQ(sweep["runs"].size(), 4u);
  std::set<std::pair<double, double>> seen;
  for (const auto& run : sweep["runs"]) {
    const auto& p = run["params"];
    EXPECT_EQ(p["strain"].get<double>(), 10 * p["L"].get<double>()) << p;
    EXPECT_EQ(p["strain_skip"].get<double>(), 4 * p["L"].get<double>()) << p;
    EXPECT_EQ(p["snapshots"], 150);
    seen.insert({p["L"].get<double>(), p["strain"].get<double>()});
  }
  EXPECT_EQ(seen, (std::set<std::pair<double, double>>{{10, 100}, {20, 200}}));
  // The same grid by hand is the same runs.
  auto again = c.post_json("/v1/sweeps", with(kPresetPoint, {{"L", {10, 20}}, {"seeds", 2}, {"strain", 100},
                                                       {"strain_skip", 40}, {"snapshots", 150}}));
  ASSERT_EQ(again.status, 202) << again.body;
  EXPECT_EQ(again.json()["deduplicated_runs"], 2) << "the L = 10 runs";
}

TEST(Presets, DefaultsAndOpenApiListThePresets) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const auto defaults = c.get("/v1/defaults").json();
  ASSERT_TRUE(defaults.contains("presets")) << defaults.dump();
  EXPECT_EQ(defaults["presets"], wetgran::describe_presets());
  bool alias = false;
  for (const auto& p : defaults["presets"])
    if (p["name"] == "paper") alias = p["alias_of"] == wetgran::find_preset("paper")->name;
  EXPECT_TRUE(alias) << defaults["presets"];
  const auto doc = c.get("/v1/openapi.json").json();
  for (const char* request : {"RunSubmission", "SweepRequest"}) {
    const auto& schema = doc["components"]["schemas"][request]["properties"]["preset"];
    EXPECT_EQ(schema, wetgran::preset_json_schema()) << request;
    EXPECT_EQ(schema["enum"], nlohmann::json({"strain-10", "strain-10L", "paper"})) << request;
  }
  EXPECT_FALSE(doc["components"]["schemas"]["RunParams"]["properties"].contains("preset"));
  EXPECT_TRUE(doc["paths"]["/v1/defaults"]["get"]["responses"]["200"]["content"]["application/json"]["schema"]
                 ["properties"]
                     .contains("presets"));
}
