// Cosine runs through a real daemon: stored, queued, run, listed and served like shear runs, with their
// protocol in the record; kept out of the shear analyses (fits, shear bands, acceptance, the missing
// counts); cosine sweeps expand their own grid; the store keeps a cosine digest per run.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "store/store.h"
#include "wetgran/parameters/run_parameters.h"
#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;
using namespace wetgran::server;

namespace {

// A shear run at the point and box of tiny_cosine_run.
nlohmann::json shear_run_at_the_cosine_point() {
  auto j = tiny_run(1, 1.0, 0.1);
  j["L"] = 6;
  return j;
}

std::vector<std::string> ids_of(const nlohmann::json& list) {
  std::vector<std::string> out;
  for (const auto& r : list["runs"]) out.push_back(r["id"]);
  return out;
}

}  // namespace

TEST(Cosine, RunIsStoredRunServedAndDeduplicatedWithItsOwnIdentity) {
  TempDir dir;
  Daemon d(dir, {"--log-level", "debug"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", tiny_cosine_run());
  ASSERT_EQ(r.status, 202) << r.body;
  const auto rec = r.json();
  const std::string id = rec["id"];
  EXPECT_EQ(rec["protocol"], "cosine");
  EXPECT_EQ(rec["params"]["protocol"], "cosine");
  EXPECT_EQ(rec["params"]["force_amplitude"], 0.01);
  EXPECT_EQ(rec["params"]["time"], 2.0);
  for (const char* shear_only : {"shear_rate", "strain", "strain_skip"})
    EXPECT_FALSE(rec["params"].contains(shear_only)) << shear_only;

  // The same submission again is the same run.
  auto again = c.post_json("/v1/runs", tiny_cosine_run());
  ASSERT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.json()["id"], id);
  EXPECT_EQ(again.json()["deduplicated"], true);

  auto shear = c.post_json("/v1/runs", shear_run_at_the_cosine_point());
  ASSERT_EQ(shear.status, 202) << shear.body;
  const std::string shear_id = shear.json()["id"];
  EXPECT_NE(shear_id, id);
  EXPECT_EQ(shear.json()["protocol"], "shear");

  const auto done = wait_state(c, id, {"done", "failed"});
  ASSERT_EQ(done["state"], "done") << done.dump() << "\n" << d.log();
  ASSERT_EQ(wait_state(c, shear_id, {"done", "failed"})["state"], "done");
  auto res = c.get("/v1/runs/" + id + "/result");
  ASSERT_EQ(res.status, 200);
  const auto result = res.json();
  EXPECT_EQ(result["status"], "ok");
  EXPECT_EQ(result["params"], done["params"]);
  EXPECT_EQ(result["snapshots"].size(), 2u);
  EXPECT_EQ(c.get("/v1/runs/" + id + "/frame").status, 200);

  // Listed by protocol; shear_rate selects shear runs only (the cosine run's column holds 0).
  EXPECT_EQ(ids_of(c.get("/v1/runs?protocol=cosine").json()), std::vector<std::string>{id});
  EXPECT_EQ(ids_of(c.get("/v1/runs?protocol=shear").json()), std::vector<std::string>{shear_id});
  EXPECT_EQ(ids_of(c.get("/v1/runs").json()).size(), 2u);
  EXPECT_TRUE(ids_of(c.get("/v1/runs?shear_rate=0").json()).empty());
  auto bad = c.get("/v1/runs?protocol=couette");
  EXPECT_EQ(bad.status, 422) << bad.body;
  EXPECT_EQ(bad.json()["field"], "protocol");
  EXPECT_EQ(bad.json()["allowed"], wetgran::run_parameter("protocol").allowed());

  // No shear digests were made for the cosine run (nor tried: the log of ingest says so for a run it tries).
  const std::string digests_of =
      "SELECT count(*) FROM digests g JOIN runs r ON r.seq = g.run_seq WHERE r.id = '";
  EXPECT_EQ(sql_scalar(d.db(), (digests_of + id + "'").c_str()), 0);
  EXPECT_EQ(sql_scalar(d.db(), (digests_of + shear_id + "'").c_str()), kDigestVariants);
  EXPECT_EQ(d.log().find("run " + id + ": no digest"), std::string::npos) << d.log();

  // The shear analyses at the same (phi, eps, L) see the shear run only, also when they recompute digests.
  for (const std::string q : {"", "&threshold=0.5"}) {
    auto f = c.get("/v1/fits?phi=0.7&eps=0.05&L=6" + q);
    ASSERT_EQ(f.status, 200) << f.body;
    EXPECT_EQ(f.json()["runs_done"], 1) << q;
    EXPECT_EQ(f.json()["missing"]["total"], 0) << q;
  }
  EXPECT_EQ(d.log().find("run " + id + ": no digest"), std::string::npos) << d.log();
  auto bands = c.get("/v1/shear-bands?eps=0.05&L=6");
  ASSERT_EQ(bands.status, 200) << bands.body;
  EXPECT_EQ(bands.json()["runs_done"], 1);

  // The uniform-shear filter does not judge a cosine run.
  auto acc = c.get("/v1/runs/" + id + "/acceptance");
  EXPECT_EQ(acc.status, 422) << acc.body;
  EXPECT_EQ(acc.json()["field"], "id");
  EXPECT_NE(acc.json()["detail"].get<std::string>().find("cosine run"), std::string::npos) << acc.body;
  EXPECT_EQ(c.get("/v1/runs/" + shear_id + "/acceptance").status, 200);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Cosine, QueuedCosineRunsAreNotWhatAFitWaitsFor) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  ASSERT_EQ(c.post_json("/v1/runs", tiny_cosine_run()).status, 202);
  auto none = c.get("/v1/fits?phi=0.7&eps=0.05&L=6");
  EXPECT_EQ(none.status, 404) << none.body;  // no shear run at the point
  ASSERT_EQ(c.post_json("/v1/runs", shear_run_at_the_cosine_point()).status, 202);
  auto f = c.get("/v1/fits?phi=0.7&eps=0.05&L=6");
  ASSERT_EQ(f.status, 200) << f.body;
  EXPECT_EQ(f.json()["missing"]["total"], 1);
  EXPECT_EQ(f.json()["missing"]["per_shear_rate"].size(), 1u);
  auto bands = c.get("/v1/shear-bands?eps=0.05&L=6").json();
  ASSERT_EQ(bands["missing"].size(), 1u);
  EXPECT_EQ(bands["missing"][0]["total"], 1);
  // A queued cosine run is not judged either, for the same reason.
  const std::string id = ids_of(c.get("/v1/runs?protocol=cosine").json()).at(0);
  EXPECT_EQ(c.get("/v1/runs/" + id + "/acceptance").status, 422);
}

TEST(Cosine, SweepExpandsTheCosineGrid) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const nlohmann::json body = {{"protocol", "cosine"},        {"phi", 0.7},           {"eps", {0.05, 0.1}},
                               {"L", 6},                      {"force_amplitude", {0.01, 0.02}},
                               {"force_start", 0.05},         {"ramp_time", {5, 10}}, {"seeds", 2},
                               {"time", 2},                   {"time_skip", 1},       {"snapshots", 2}};
  auto r = c.post_json("/v1/sweeps", body);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto sweep = r.json();
  ASSERT_EQ(sweep["runs"].size(), 16u);
  EXPECT_EQ(sweep["created_runs"], 16);
  std::set<std::tuple<double, double, double, int>> grid;
  for (const auto& run : sweep["runs"]) {
    const auto& p = run["params"];
    EXPECT_EQ(run["protocol"], "cosine");
    EXPECT_EQ(p["protocol"], "cosine");
    EXPECT_EQ(p["phi"], 0.7);
    EXPECT_EQ(p["L"], 6.0);
    EXPECT_EQ(p["force_start"], 0.05);
    EXPECT_EQ(p["time"], 2.0);
    EXPECT_FALSE(p.contains("shear_rate"));
    grid.insert({p["eps"].get<double>(), p["force_amplitude"].get<double>(), p["ramp_time"].get<double>(),
                 p["seed"].get<int>()});
  }
  EXPECT_EQ(grid.size(), 16u);  // 2 eps x 2 amplitudes x 2 ramps x seeds 1..2
  // In grid order: the first parameter varies slowest, the seeds fastest.
  const auto& first = sweep["runs"][0]["params"];
  const auto& second = sweep["runs"][1]["params"];
  const auto& third = sweep["runs"][2]["params"];
  const auto& last = sweep["runs"][15]["params"];
  EXPECT_EQ(std::make_tuple(first["eps"], first["force_amplitude"], first["ramp_time"], first["seed"]),
            std::make_tuple(nlohmann::json(0.05), nlohmann::json(0.01), nlohmann::json(5.0), nlohmann::json(1)));
  EXPECT_EQ(second["seed"], 2);
  EXPECT_EQ(third["ramp_time"], 10.0);
  EXPECT_EQ(std::make_tuple(last["eps"], last["force_amplitude"], last["ramp_time"], last["seed"]),
            std::make_tuple(nlohmann::json(0.1), nlohmann::json(0.02), nlohmann::json(10.0), nlohmann::json(2)));
  EXPECT_EQ(c.get("/v1/runs?limit=1000&protocol=cosine").json()["runs"].size(), 16u);

  // The same grid again reuses every run.
  auto again = c.post_json("/v1/sweeps", body);
  ASSERT_EQ(again.status, 202);
  EXPECT_EQ(again.json()["deduplicated_runs"], 16);
  // A value of force_start may be "none" (no ramp), in a list too.
  nlohmann::json fixed = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 6}, {"force_amplitude", 0.03},
                          {"force_start", {"none"}}, {"time", 2}, {"time_skip", 1}, {"snapshots", 2}};
  auto f = c.post_json("/v1/sweeps", fixed);
  ASSERT_EQ(f.status, 202) << f.body;
  EXPECT_EQ(f.json()["runs"][0]["params"]["force_start"], "none");
}

TEST(Cosine, BadCosineSweepsAreRefusedByFieldAndGridRunAndStoreNothing) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const nlohmann::json good = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 6},
                               {"force_amplitude", {0.01}}, {"time", 2}, {"time_skip", 1}, {"snapshots", 2}};
  const auto with = [&](const char* key, const nlohmann::json& v) {
    auto b = good;
    if (v.is_null()) b.erase(key);
    else b[key] = v;
    return b;
  };
  struct Case {
    const char* what;
    nlohmann::json body;
    std::string field, in_detail;
  };
  const std::vector<Case> cases = {
      {"shear rates", with("shear_rate", {0.1, 0.2}), "shear_rate", "not a grid parameter of a cosine sweep"},
      {"a shear rate", with("shear_rate", 0.1), "shear_rate", "must be 0 or absent"},
      {"a strain", with("strain", 3), "strain", "not a parameter of protocol cosine"},
      {"no amplitude", with("force_amplitude", nullptr), "force_amplitude", "sweep needs 'force_amplitude'"},
      {"an amplitude out of range", with("force_amplitude", {0.01, 200}), "force_amplitude[1]", "grid run 1 ("},
      {"a dry point", with("eps", {0.05, 0}), "eps[1]", "grid run 1 (phi=0.7, eps=0, L=6, force_amplitude=0.01, seed=1)"},
      {"a start without a ramp", with("force_start", {"none", 0.1}), "force_start[1]", "grid run 1"},
      {"a word that is not one", with("force_start", {"auto"}), "force_start[0]", "must be a number or \"none\""},
      {"a protocol that is not one", with("protocol", "couette"), "protocol", ""},
      {"shear with amplitudes", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"force_amplitude", {0.01}}},
       "force_amplitude", "not a grid parameter of a shear sweep"},
  };
  for (const auto& k : cases) {
    auto r = c.post_json("/v1/sweeps", k.body);
    EXPECT_EQ(r.status, 422) << k.what << ": " << r.body;
    EXPECT_EQ(r.json()["field"], k.field) << k.what << ": " << r.body;
    EXPECT_NE(r.json()["detail"].get<std::string>().find(k.in_detail), std::string::npos) << k.what << ": " << r.body;
  }
  EXPECT_TRUE(c.get("/v1/runs").json()["runs"].empty());
  EXPECT_TRUE(c.get("/v1/sweeps").json()["sweeps"].empty());
  EXPECT_EQ(c.post_json("/v1/sweeps", good).status, 202);
}

TEST(Cosine, AdmissionNamesTheTimeOfACosineOrStressRun) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-run-cpu", "1"});
  d.start();
  auto c = d.client();
  auto long_run = tiny_cosine_run();
  long_run["L"] = 40;
  long_run["time"] = 1e5;
  auto r = c.post_json("/v1/runs", long_run);
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "time");
  EXPECT_NE(r.json()["detail"].get<std::string>().find("shorten the time"), std::string::npos) << r.body;
  EXPECT_EQ(c.post_json("/v1/runs", tiny_cosine_run()).status, 202);
  // A stress run's length is a time too.
  const nlohmann::json long_stress = {{"protocol", "stress"}, {"phi", 0.78}, {"eps", 0.05}, {"L", 40},
                                      {"stress", 0.1},        {"time", 1e5}};
  auto s = c.post_json("/v1/runs", long_stress);
  ASSERT_EQ(s.status, 422) << s.body;
  EXPECT_EQ(s.json()["field"], "time") << s.body;
  EXPECT_NE(s.json()["detail"].get<std::string>().find("shorten the time"), std::string::npos) << s.body;
}

TEST(CosineStore, CosineDigestColumnRoundTrip) {
  TempDir dir;
  Store s(dir.file("s.db"));
  const auto cosine = wetgran::run_spec_from_json(tiny_cosine_run(1));
  const auto other_point = wetgran::run_spec_from_json([] {
    auto j = tiny_cosine_run(2);
    j["eps"] = 0.1;
    return j;
  }());
  const auto shear = wetgran::run_spec_from_json(shear_run_at_the_cosine_point());
  const std::string a = s.runs().submit(cosine, 0).run.id, b = s.runs().submit(other_point, 0).run.id;
  const std::string sh = s.runs().submit(shear, 0).run.id;
  EXPECT_EQ(s.runs().get_run(a)->protocol, wetgran::Protocol::Cosine);
  EXPECT_EQ(s.runs().get_run(sh)->protocol, wetgran::Protocol::Shear);
  EXPECT_TRUE(s.digest_rows().cosine_digests({}, {}, {}).empty());  // none done yet

  const nlohmann::json digest = {{"id", a}, {"arrested", true}, {"arrest_force", 0.0125}, {"force_start", nullptr},
                                 {"nested", {{"list", {1, 2.5, "x"}}}}};
  Completion with;
  with.result = Blob{"identity", "{\"status\":\"ok\"}"};
  with.cosine_digest = digest.dump();
  Completion other = with;
  other.cosine_digest = R"({"id":"b"})";
  Completion without;
  without.result = with.result;
  while (auto claimed = s.runs().claim_next()) {
    if (claimed->id == b) continue;  // b stays running for now
    ASSERT_TRUE(s.runs().complete(claimed->id, claimed->id == a ? with : without));
  }
  auto rows = s.digest_rows().cosine_digests({}, {}, {});
  ASSERT_EQ(rows.size(), 1u);  // b is not done; shear runs never have one
  EXPECT_EQ(rows[0].id, a);
  EXPECT_EQ(rows[0].phi, 0.7);
  EXPECT_EQ(rows[0].eps, 0.05);
  EXPECT_EQ(rows[0].L, 6.0);
  EXPECT_EQ(nlohmann::json::parse(rows[0].json), digest);

  ASSERT_TRUE(s.runs().complete(b, other));
  rows = s.digest_rows().cosine_digests({}, {}, {});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].id, b);  // ordered by eps
  EXPECT_EQ(s.digest_rows().cosine_digests({}, 0.1, {}).size(), 1u);
  EXPECT_EQ(s.digest_rows().cosine_digests(0.7, 0.05, 6.0).at(0).id, a);
  EXPECT_TRUE(s.digest_rows().cosine_digests({}, {}, 8.0).empty());
  EXPECT_TRUE(s.digest_rows().cosine_digests(0.6, {}, {}).empty());
  // The runs of each protocol by the list filter.
  RunFilter f;
  f.protocol = wetgran::Protocol::Cosine;
  EXPECT_EQ(s.runs().list_runs(f, 0, 10).size(), 2u);
  f.protocol = wetgran::Protocol::Shear;
  EXPECT_EQ(s.runs().list_runs(f, 0, 10).size(), 1u);
}
