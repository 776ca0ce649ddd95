// Extending a run (docs/api.md, Extending a run): POST /v1/runs/{id}/extend on a real daemon queues the run that
// continues a done run's trajectory; it is the run a submit of its parameters would be (same id, deduplicated),
// records its parent, continues from the parent's final checkpoint kept beside the store, and its result is
// the result of that run computed from step 0 (timings and provenance aside), also when the parent's final
// checkpoint is gone (then from step 0, "continued_from": null). Bad lengths are 400 naming the field.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_extension.h"

using namespace wgtest;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

nlohmann::json comparable_result(nlohmann::json result) {
  for (const char* k : {"cpu_seconds", "wall_seconds", "resumed_at_steps", "provenance", "frame", "checkpoint_note"})
    result.erase(k);
  return result;
}

// The result and the frame of the run with these parameters computed in this process from step 0.
std::pair<nlohmann::json, nlohmann::json> fresh(const nlohmann::json& params) {
  const nlohmann::json j = wetgran::to_json(wetgran::run_simulation(wetgran::run_spec_from_json(params)));
  return {comparable_result(j), j.at("frame")};
}

// Extends `parent` to `strain`, waits for the child and checks it against the same run from step 0; returns
// the child's result.
nlohmann::json extend_and_check(const Client& c, const std::string& parent, const nlohmann::json& body) {
  const Response r = c.post_json("/v1/runs/" + parent + "/extend", body);
  EXPECT_EQ(r.status, 201) << r.body;
  const nlohmann::json child = r.json();
  EXPECT_EQ(child["reused"], false);
  EXPECT_EQ(child["parent"], parent);
  EXPECT_EQ(r.header("location"), "/v1/runs/" + child["id"].get<std::string>());
  const std::string id = child["id"];
  const nlohmann::json done = wait_state(c, id, {"done", "failed"});
  EXPECT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["parent"], parent) << "GET /v1/runs/{id} shows the parent";
  EXPECT_EQ(id, wetgran::spec_hash(wetgran::run_spec_from_json(done["params"])))
      << "the id a submit of the child's parameters gets";
  const nlohmann::json result = c.get("/v1/runs/" + id + "/result").json();
  const auto [expected, frame] = fresh(done["params"]);
  EXPECT_EQ(comparable_result(result), expected) << "the child equals the same run from step 0";
  EXPECT_EQ(c.get("/v1/runs/" + id + "/frame").json(), frame);
  return result;
}

}  // namespace

TEST(Extend, ChildContinuesTheParentAndEqualsAFreshRun) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  // strain 1, measuring from 0.5, 5 snapshots: spacing 0.125.
  const std::string parent = c.post_json("/v1/runs", tiny_run(11, 1.0)).json()["id"];
  ASSERT_EQ(wait_state(c, parent, {"done", "failed"})["state"], "done");
  EXPECT_EQ(c.get("/v1/runs/" + parent).json()["parent"], nullptr);
  const fs::path checkpoints = dir.path() / "wetgran.db.checkpoints";
  ASSERT_TRUE(fs::exists(checkpoints / (parent + ".ckpt"))) << "a done run keeps its final checkpoint";

  const nlohmann::json result = extend_and_check(c, parent, {{"strain", 1.5}});
  EXPECT_EQ(result["params"]["snapshots"], 9);
  EXPECT_EQ(result["snapshots"].size(), 9u);
  EXPECT_EQ(result["provenance"]["continued_from"], parent) << d.log();
  const std::string child = wetgran::spec_hash(wetgran::run_spec_from_json(result["params"]));

  // Again: the same child, reused.
  const Response again = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 1.5}});
  EXPECT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.json()["id"], child);
  EXPECT_EQ(again.json()["reused"], true);
  // And its own extension continues the child.
  const nlohmann::json grandchild = extend_and_check(c, child, {{"strain", 1.75}});
  EXPECT_EQ(grandchild["provenance"]["continued_from"], child);

  // Without the parent's final checkpoint the child runs from step 0: the same bits.
  ASSERT_TRUE(fs::remove(checkpoints / (parent + ".ckpt")));
  const nlohmann::json from_zero = extend_and_check(c, parent, {{"strain", 2.0}});
  EXPECT_EQ(from_zero["provenance"]["continued_from"], nullptr);
  EXPECT_FALSE(from_zero.contains("resumed_at_steps"));

  // A cosine run extends in time (with an arrest window shorter than the run: a longer one is clamped to the
  // parent's length, and the child, which samples the flow at another interval, runs from step 0).
  nlohmann::json cosine_params = tiny_cosine_run(3);
  cosine_params["arrest_window"] = 0.5;
  const std::string cosine = c.post_json("/v1/runs", cosine_params).json()["id"];
  ASSERT_EQ(wait_state(c, cosine, {"done", "failed"})["state"], "done");
  const nlohmann::json cosine_child = extend_and_check(c, cosine, {{"time", 4}});  // spacing 1
  EXPECT_EQ(cosine_child["provenance"]["continued_from"], cosine);
}

TEST(Extend, BadRequestsNameTheField) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  const std::string parent = c.post_json("/v1/runs", tiny_run(12, 1.0)).json()["id"];
  const std::string queued = c.post_json("/v1/runs", tiny_run(13, 300.0)).json()["id"];
  ASSERT_EQ(wait_state(c, parent, {"done", "failed"})["state"], "done");

  const auto problem = [&](const std::string& id, const nlohmann::json& body, int status, const char* field) {
    const Response r = c.post_json("/v1/runs/" + id + "/extend", body);
    EXPECT_EQ(r.status, status) << body.dump() << ": " << r.body;
    EXPECT_EQ(r.json()["field"], field) << r.body;
    return r.json();
  };
  const nlohmann::json shorter = problem(parent, {{"strain", 0.5}}, 400, "strain");
  EXPECT_NE(shorter["detail"].get<std::string>().find("not longer"), std::string::npos) << shorter.dump();
  problem(parent, {{"strain", 1.0}}, 400, "strain");
  // A misspelt field: the suggestion of the command line's unknown options (wetgran/support/edit_distance.h).
  const nlohmann::json typo = problem(parent, {{"strian", 1.5}}, 400, "strian");
  EXPECT_EQ(typo["detail"], "unknown field strian; did you mean strain?") << typo.dump();
  // A strain beyond the longest extension, also one too large for the number of spacings to be finite: the
  // allowed values run from one spacing more to the longest the strain and snapshot ranges leave room for (here
  // the snapshot count's binds: 5 + k <= 100000).
  for (double huge : {2e6, 1.7e308}) {
    const nlohmann::json far = problem(parent, {{"strain", huge}}, 400, "snapshots");
    const std::string allowed = far["allowed"].get<std::string>();
    EXPECT_EQ(allowed.find("inf"), std::string::npos) << far.dump();
    EXPECT_EQ(allowed.rfind("1.125 to ", 0), 0u) << far.dump();
    EXPECT_NE(far["detail"].get<std::string>().find("beyond the longest extension"), std::string::npos) << far.dump();
  }
  problem(parent, {{"strain", "long"}}, 400, "strain");
  problem(parent, {{"time", 2}}, 400, "time");
  problem(parent, {{"strain", 1.5}, {"eps", 0.1}}, 400, "eps");
  problem("0123456789abcdef", {{"strain", 1.5}}, 404, "id");
  problem(queued, {{"strain", 1.5}}, 409, "state");
  EXPECT_EQ(c.get("/v1/runs?limit=10").json()["runs"].size(), 2u) << "nothing was queued";
}

TEST(Extend, AStrainOffTheRunsGridIsMetWithRespacedSnapshots) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  const std::string parent = c.post_json("/v1/runs", tiny_run(14, 1.0)).json()["id"];  // spacing 0.125 from 0.5
  ASSERT_EQ(wait_state(c, parent, {"done", "failed"})["state"], "done");
  const Response r = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 1.2}});
  ASSERT_EQ(r.status, 201) << r.body;
  const nlohmann::json child = r.json();
  EXPECT_EQ(child["parent"], parent);
  EXPECT_EQ(child["params"]["strain"], 1.2);
  EXPECT_EQ(child["params"]["snapshots"], 7);  // 5 + round(0.2 / 0.125)
  const std::string note = child.value("extension_note", "");
  EXPECT_NE(note.find("spacing 0.125:"), std::string::npos) << r.body;
  EXPECT_NE(note.find("computed from the start"), std::string::npos) << r.body;
  ASSERT_EQ(wait_state(c, child["id"], {"done", "failed"})["state"], "done");
  const nlohmann::json result = c.get("/v1/runs/" + child["id"].get<std::string>() + "/result").json();
  ASSERT_EQ(result["snapshots"].size(), 7u);
  EXPECT_NEAR(result["snapshots"].back()["strain"].get<double>(), 1.2, 1e-3);  // the step nearest 1.2
  // On the grid the answer has no note.
  const Response on_grid = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 1.25}});
  ASSERT_EQ(on_grid.status, 201) << on_grid.body;
  EXPECT_FALSE(on_grid.json().contains("extension_note")) << on_grid.body;
}
