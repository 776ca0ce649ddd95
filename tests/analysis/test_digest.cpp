// digest_run on result-JSON-shaped objects built here: which snapshots count, what their means are,
// which profiles are used, and how malformed or failed results are reported.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "wetgran/analysis/digest.h"
#include "wetgran/run/run_spec.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

constexpr double kGd = 0.1, kL = 20;

// Four uniform snapshots and two banded ones with anomalously low stress (paper §III.C).
json mixed_result() {
  synth::RunParams p;
  p.shear_rate = kGd;
  std::vector<json> snaps;
  const auto ideal = synth::ideal_profile(kGd, kL), band = synth::banded_profile(kGd, kL);
  snaps.push_back(synth::snapshot(4.0, ideal, {1.0, 0.10, 0.11, 1.2}));
  snaps.push_back(synth::snapshot(5.0, band, {9.0, 0.01, 0.01, 9.0}));
  snaps.push_back(synth::snapshot(6.0, ideal, {2.0, 0.20, 0.21, 2.2}));
  snaps.push_back(synth::snapshot(7.0, ideal, {3.0, 0.30, 0.31, 3.2}));
  snaps.push_back(synth::snapshot(8.0, band, {9.0, 0.01, 0.01, 9.0}));
  snaps.push_back(synth::snapshot(9.0, ideal, {4.0, 0.40, 0.41, 4.2}));
  return synth::result(p, snaps);
}

}  // namespace

TEST(Digest, AveragesOnlyAcceptedSnapshots) {
  const auto d = wa::digest_run(mixed_result(), {}, "run-1");
  EXPECT_EQ(d.id, "run-1");
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(d.accepted, 4);
  EXPECT_EQ(d.rejected, 2);
  EXPECT_DOUBLE_EQ(d.mean_xx, 2.5);
  EXPECT_DOUBLE_EQ(d.mean_xy, 0.25);
  EXPECT_DOUBLE_EQ(d.mean_yx, 0.26);
  EXPECT_DOUBLE_EQ(d.mean_yy, 2.7);
  EXPECT_DOUBLE_EQ(d.rejected_fraction(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(d.phi, 0.78);
  EXPECT_DOUBLE_EQ(d.shear_rate, kGd);
  EXPECT_EQ(d.seed, 1u);
  EXPECT_EQ(d.N, 194);
  EXPECT_DOUBLE_EQ(d.cpu_seconds, 10);
  EXPECT_DOUBLE_EQ(d.nu_measured, 1.9);
}

TEST(Digest, WindowModeUsesWindowProfilesAndStresses) {
  synth::RunParams p;
  p.shear_rate = kGd;
  const auto ideal = synth::ideal_profile(kGd, kL), band = synth::banded_profile(kGd, kL);
  // Instantaneous profile banded, window profile uniform (and the reverse): the modes must disagree.
  std::vector<json> snaps = {
      synth::snapshot(4, band, {1, 1, 1, 1}, true, ideal, {5, 0.5, 0.5, 5}),
      synth::snapshot(5, ideal, {2, 2, 2, 2}, true, band, {6, 0.6, 0.6, 6}),
      synth::snapshot(6, ideal, {3, 3, 3, 3}, true, ideal, {7, 0.7, 0.7, 7}),
      synth::snapshot(7, ideal, {3, 3, 3, 3}, true, ideal, {8, 0.8, 0.8, 8}, /*window_steps=*/0),
  };
  const json r = synth::result(p, snaps);
  const auto inst = wa::digest_run(r, {}, "x");
  EXPECT_EQ(inst.accepted, 3);
  EXPECT_EQ(inst.rejected, 1);
  EXPECT_DOUBLE_EQ(inst.mean_xy, (2.0 + 3 + 3) / 3);

  wa::FilterOptions win;
  win.use_window = true;
  const auto w = wa::digest_run(r, win, "x");
  EXPECT_EQ(w.accepted, 2);  // the empty window (steps = 0) is skipped
  EXPECT_EQ(w.rejected, 1);
  EXPECT_DOUBLE_EQ(w.mean_xy, (0.5 + 0.7) / 2);
  EXPECT_TRUE(w.filter.use_window);
}

TEST(Digest, WindowModeSkipsTheFirstSnapshotWithoutAWindow) {
  // As the engine writes it: the first of several snapshots (at strain_skip) has no window.
  synth::RunParams p;
  p.shear_rate = kGd;
  const auto ideal = synth::ideal_profile(kGd, kL), band = synth::banded_profile(kGd, kL);
  std::vector<json> snaps = {
      synth::snapshot(4, ideal, {1, 1, 1, 1}),
      synth::snapshot(5, ideal, {2, 2, 2, 2}, true, ideal, {5, 0.5, 0.5, 5}),
      synth::snapshot(6, ideal, {3, 3, 3, 3}, true, band, {6, 0.6, 0.6, 6}),
  };
  wa::FilterOptions win;
  win.use_window = true;
  const auto w = wa::digest_run(synth::result(p, snaps), win, "x");
  EXPECT_EQ(w.accepted, 1);
  EXPECT_EQ(w.rejected, 1);
  EXPECT_DOUBLE_EQ(w.mean_xy, 0.5);
  EXPECT_DOUBLE_EQ(w.rejected_fraction(), 0.5);  // the skipped snapshot is neither accepted nor rejected
  // A run with no window at all (window averages off) stays an error, naming the last snapshot's window.
  for (auto& s : snaps) s.erase("window");
  try {
    wa::digest_run(synth::result(p, snaps), win, "x");
    FAIL() << "digested a run without windows in window mode";
  } catch (const wetgran::ValidationError& e) {
    EXPECT_EQ(e.field(), "snapshots[2].window");
    EXPECT_NE(std::string(e.what()).find("window averages on"), std::string::npos) << e.what();
  }
}

TEST(Digest, FailedRunKeepsItsStatusAndNoStatistics) {
  synth::RunParams p;
  p.status = "failed";
  const auto d = wa::digest_run(synth::result(p, {}), {}, "bad");
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.status, "failed");
  EXPECT_NE(d.error.find("overlap"), std::string::npos);
  EXPECT_EQ(d.snapshots(), 0);
}

TEST(Digest, RunWithoutAcceptedSnapshotIsStillADigest) {
  synth::RunParams p;
  p.shear_rate = kGd;
  const auto band = synth::banded_profile(kGd, kL);
  const auto d =
      wa::digest_run(synth::result(p, {synth::snapshot(4, band, {}), synth::snapshot(5, band, {})}), {}, "b");
  EXPECT_EQ(d.accepted, 0);
  EXPECT_EQ(d.rejected, 2);
  EXPECT_DOUBLE_EQ(d.rejected_fraction(), 1.0);
  EXPECT_TRUE(wa::to_json(d)["mean"]["xy"].is_null());
}

TEST(Digest, MissingProfilesAreAClearError) {
  json r = mixed_result();
  r["snapshots"][2].erase("stripes");
  try {
    wa::digest_run(r, {}, "x");
    FAIL() << "digested a result without profiles";
  } catch (const wetgran::ValidationError& e) {
    EXPECT_EQ(e.field(), "snapshots[2].stripes");
    EXPECT_NE(std::string(e.what()).find("profiles on"), std::string::npos);
  }
  wa::FilterOptions win;
  win.use_window = true;
  EXPECT_THROW(wa::digest_run(mixed_result(), win, "x"), wetgran::ValidationError);  // no window recorded
}

TEST(Digest, MalformedFieldsNameTheirPath) {
  auto expect_field = [](json r, const std::string& field) {
    try {
      wa::digest_run(r, {}, "x");
      ADD_FAILURE() << "accepted a result with a bad " << field;
    } catch (const wetgran::ValidationError& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  json r = mixed_result();
  r["params"].erase("phi");
  expect_field(r, "params.phi");
  r = mixed_result();
  r["snapshots"][0]["stress"]["xy"] = "high";
  expect_field(r, "snapshots[0].stress.xy");
  r = mixed_result();
  r["snapshots"][3]["stripes"]["v_y"].erase(0);
  expect_field(r, "snapshots[3].stripes.v_y");
  r = mixed_result();
  r.erase("summary");
  expect_field(r, "summary");
}

TEST(Digest, RoundTripsThroughJson) {
  const auto d = wa::digest_run(mixed_result(), {wa::FilterMode::Amplitude, 0.25, false}, "run-7");
  const auto back = wa::digest_from_json(json::parse(wa::to_json(d).dump()));
  EXPECT_EQ(back.id, d.id);
  EXPECT_EQ(back.status, d.status);
  EXPECT_EQ(back.seed, d.seed);
  EXPECT_EQ(back.N, d.N);
  EXPECT_EQ(back.accepted, d.accepted);
  EXPECT_EQ(back.rejected, d.rejected);
  EXPECT_EQ(back.filter, d.filter);
  EXPECT_EQ(back.protocol, d.protocol);
  EXPECT_EQ(json::parse(d.protocol), json({{"strain", 10.0}, {"strain_skip", 4.0}, {"snapshots", 6}}))
      << d.protocol;  // the point, the seed and what is only recorded are not protocol
  for (wa::Component c : wa::kComponents) EXPECT_DOUBLE_EQ(back.stress_mean(c), d.stress_mean(c));
  EXPECT_DOUBLE_EQ(back.phi, d.phi);
  EXPECT_DOUBLE_EQ(back.n_a, d.n_a);
  EXPECT_DOUBLE_EQ(back.cpu_seconds, d.cpu_seconds);
  EXPECT_DOUBLE_EQ(back.nu_measured, d.nu_measured);
}
