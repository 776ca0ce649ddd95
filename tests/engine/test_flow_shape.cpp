// The fine velocity profile (run parameter fine_stripes) and the shape of a cosine run's flow
// (engine/flow_shape.h): hand-made disks, synthetic profiles with known answers, and whole runs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/flow_shape.h"
#include "hand_made.h"
#include "wetgran/engine.h"

using namespace wetgran;
using wetgran::testing::make_disks;

namespace {

constexpr double kShapeTwoPi = 2.0 * units::kPi;

Snapshot with_profile(std::vector<double> v) {
  Snapshot s;
  s.fine_v_y = std::move(v);
  return s;
}

// v_k = V cos(2 pi x_k / L + phase) + offset at the centres of n stripes.
std::vector<double> sampled_cosine(int n, double V, double phase, double offset) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = V * std::cos(kShapeTwoPi * (k + 0.5) / n + phase) + offset;
  return v;
}

RunSpec shape_cosine_spec(nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json j = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 10.0}, {"force_amplitude", 0.2},
                      {"time", 30.0},         {"time_skip", 10.0}, {"snapshots", 5}, {"frame", false}};
  j.update(extra);
  return run_spec_from_json(j);
}

}  // namespace

TEST(FlowShape, FineProfileIsTheMassWeightedMeanPerStripeAndNaNWhereEmpty) {
  // L = 4, 4 stripes of width 1: two disks in stripe 0 (one large), one in stripe 2, none in 1 and 3.
  auto p = make_disks({{0.2, 1.0, 0.0, 1.0, false}, {0.7, 3.0, 0.0, -2.0, true}, {2.5, 2.0, 0.0, 0.5, false}});
  const auto v = engine::fine_velocity_profile(p, 4.0, 4);
  ASSERT_EQ(v.size(), 4u);
  const double ms = p.mass[0], ml = p.mass[1];
  EXPECT_DOUBLE_EQ(v[0], (ms * 1.0 + ml * -2.0) / (ms + ml));
  EXPECT_TRUE(std::isnan(v[1]));
  EXPECT_DOUBLE_EQ(v[2], 0.5);
  EXPECT_TRUE(std::isnan(v[3]));
}

TEST(FlowShape, ACosineProfileHasItsWholeVarianceInTheFirstModeAndTheCosineGradient) {
  const int n = 24;
  const double L = 18, V = 0.4;
  // A phase shift and a mean velocity change neither the mode's share nor the gradient.
  const std::vector<Snapshot> snaps = {with_profile(sampled_cosine(n, V, 0.3, 0.05)),
                                       with_profile(sampled_cosine(n, V, 0.3, 0.05))};
  const auto f = engine::flow_shape(snaps, L, V, 10.0, 200);
  EXPECT_EQ(f.stripes, n);
  EXPECT_EQ(f.snapshots, 2);
  ASSERT_TRUE(f.first_mode_fraction && f.mean_abs_gradient && f.mean_abs_gradient_cosine && f.nu_flow_gradient);
  EXPECT_NEAR(*f.first_mode_fraction, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(*f.mean_abs_gradient_cosine, 4 * V / L);
  // A sampled cosine: sum |jumps| = 2 (max - min) of the samples, within cos(pi/n) of 4 V.
  EXPECT_LE(*f.mean_abs_gradient, 4 * V / L * (1 + 1e-12));
  EXPECT_GE(*f.mean_abs_gradient, 4 * V * std::cos(units::kPi / n) / L * (1 - 1e-12));
  EXPECT_DOUBLE_EQ(*f.nu_flow_gradient, 10.0 / (200 * *f.mean_abs_gradient));
}

TEST(FlowShape, ALocalisedFlowHasLessInTheFirstModeAndAGradientUnlikeTheCosines) {
  // Two plugs moving at +-V with the shear in two stripes at x = L/4 and 3L/4 (a square wave): the first
  // mode holds 8/pi^2 of a square wave's variance; the gradient is 4 V / L as for the cosine of amplitude V,
  // but the first mode's amplitude is 4 V / pi, so the cosine assumption reads a gradient 4/pi too high.
  const int n = 20;
  const double L = 20, V = 0.3;
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = std::cos(kShapeTwoPi * (k + 0.5) / n) > 0 ? V : -V;
  const auto f = engine::flow_shape({with_profile(v)}, L, 4 * V / units::kPi, 1.0, 100);
  ASSERT_TRUE(f.first_mode_fraction && f.mean_abs_gradient);
  EXPECT_LT(*f.first_mode_fraction, 0.85);
  EXPECT_GT(*f.first_mode_fraction, 0.75);  // 8/pi^2 = 0.81 for the continuous square wave
  EXPECT_DOUBLE_EQ(*f.mean_abs_gradient, 4 * V / L);
  EXPECT_NEAR(*f.mean_abs_gradient_cosine / *f.mean_abs_gradient, 4 / units::kPi, 1e-12);
}

TEST(FlowShape, SnapshotsWithAnEmptyStripeAreLeftOut) {
  std::vector<double> hole = sampled_cosine(10, 1.0, 0, 0);
  hole[3] = std::nan("");
  const auto f = engine::flow_shape({with_profile(hole), with_profile(sampled_cosine(10, 0.5, 0, 0))}, 10, 0.5, 1, 10);
  EXPECT_EQ(f.snapshots, 1);
  EXPECT_NEAR(f.profile[0], 0.5 * std::cos(kShapeTwoPi * 0.05), 1e-15);
  const auto none = engine::flow_shape({with_profile(hole)}, 10, 0.5, 1, 10);
  EXPECT_EQ(none.snapshots, 0);
  EXPECT_TRUE(none.profile.empty());
  EXPECT_FALSE(none.first_mode_fraction || none.mean_abs_gradient || none.nu_flow_gradient);
}

TEST(FlowShape, TenFineStripesAreTheTenStripeProfile) {
  // The same definition (centre-of-mass v_y per stripe, lab frame) computed two ways.
  const RunResult r = run_simulation(shape_cosine_spec({{"fine_stripes", 10}}));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  for (const auto& s : r.snapshots) {
    ASSERT_EQ(s.fine_v_y.size(), 10u);
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(s.fine_v_y[k], s.v_y[k], 1e-12) << "stripe " << k;
  }
  ASSERT_TRUE(r.summary.flow_shape);
  EXPECT_EQ(r.summary.flow_shape->snapshots, 5);
  EXPECT_EQ(r.summary.flow_shape->stripes, 10);
}

TEST(FlowShape, FineStripesChangeNothingElseAndAreRecordedOnlyWhenAsked) {
  const RunResult plain = run_simulation(shape_cosine_spec());
  const RunResult fine = run_simulation(shape_cosine_spec({{"fine_stripes", 10}}));
  nlohmann::json a = to_json(plain), b = to_json(fine);
  EXPECT_FALSE(a["params"].contains("fine_stripes"));
  EXPECT_FALSE(a["snapshots"][0].contains("fine_stripes"));
  EXPECT_FALSE(a["summary"].contains("flow_shape"));
  EXPECT_EQ(b["params"]["fine_stripes"], 10);
  EXPECT_EQ(b["snapshots"][0]["fine_stripes"]["v_y"].size(), 10u);
  EXPECT_EQ(b["summary"]["flow_shape"]["stripes"], 10);
  // Everything else is the same run, bit for bit; a run at the default keeps the identity it had.
  for (auto* j : {&a, &b}) {
    j->erase("cpu_seconds");
    j->erase("wall_seconds");
    (*j)["params"].erase("fine_stripes");
    (*j)["summary"].erase("flow_shape");
    for (auto& s : (*j)["snapshots"]) s.erase("fine_stripes");
  }
  EXPECT_EQ(a, b);
  EXPECT_EQ(canonical_string(shape_cosine_spec({{"fine_stripes", 0}})), canonical_string(shape_cosine_spec()));
  EXPECT_NE(spec_hash(shape_cosine_spec({{"fine_stripes", 10}})), spec_hash(shape_cosine_spec()));
}

TEST(FlowShape, StripesNarrowerThanADiskAreRefused) {
  try {
    shape_cosine_spec({{"fine_stripes", 11}});  // L = 10
    FAIL() << "accepted 11 stripes in L = 10";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "fine_stripes");
    EXPECT_NE(e.allowed().find("[0, 10]"), std::string::npos) << e.allowed();
  }
  EXPECT_THROW(shape_cosine_spec({{"fine_stripes", -1}}), ValidationError);
  EXPECT_NO_THROW(shape_cosine_spec({{"fine_stripes", 10}}));
}
