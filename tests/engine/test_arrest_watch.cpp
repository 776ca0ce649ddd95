// ArrestWatch on recorded trajectories: X(t) series made by hand (a steady flow, a flow that stops, a stop
// followed by slips, a pause then a restart), fed as the flow amplitude V = dX/dt step by step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/arrest_watch.h"

namespace {

using wetgran::engine::ArrestWatch;

// dt = 0.1 tau, arrest_window = 20 tau (200 steps), a run of 100 tau, sampled every 3 steps.
constexpr double kDt = 0.1;
constexpr std::int64_t kWindow = 200, kSteps = 1000;

// A trajectory piece: `steps` steps at flow amplitude V (D/tau).
struct Piece {
  std::int64_t steps;
  double V;
};

// A slip: the packing moves by `by` D within 1 tau (10 steps), then rests for `rest` steps.
std::vector<Piece> slip(double by, std::int64_t rest) { return {{10, by / 1.0}, {rest, 0.0}}; }

ArrestWatch watch(const std::vector<Piece>& pieces) {
  ArrestWatch w(kWindow, kSteps, kDt);
  w.start(pieces.front().V);
  std::int64_t n = 0;
  for (const auto& p : pieces)
    for (std::int64_t k = 0; k < p.steps; ++k) w.add(++n, p.V);
  return w;
}

double t_a(const ArrestWatch& w) { return w.arrest_step() * kDt; }

TEST(ArrestWatch, ASteadyFlowHasNotArrested) {
  const ArrestWatch w = watch({{1000, 0.3}});
  EXPECT_FALSE(w.arrested());
  EXPECT_NEAR(w.displacement(), 30.0, 1e-9);
}

TEST(ArrestWatch, AFlowThatStopsArrestedWhenItStopped) {
  // 0.3 D/tau for 40 tau, then at rest: the flow stopped at t = 40 tau.
  const ArrestWatch stopped = watch({{400, 0.3}, {600, 0.0}});
  EXPECT_TRUE(stopped.arrested());
  EXPECT_NEAR(t_a(stopped), 40.0, 0.5) << "within kArrestDistance / V = 0.33 tau of the stop";
  // Stopped for less than a window (at t = 85 tau of a 100 tau run): not yet arrested.
  EXPECT_FALSE(watch({{850, 0.3}, {150, 0.0}}).arrested());
}

TEST(ArrestWatch, SlipsAfterTheStopDoNotMoveTheArrest) {
  // The flow stops at t = 40 tau; the jammed packing then slips by 0.2 D at t = 46, 59 and 79 tau. The last
  // slip lies within the final window: the rule that asks X to stay within 0.1 D of its final value during
  // the last window calls this run flowing, and would put t_a at the last slip.
  std::vector<Piece> run{{400, 0.3}, {50, 0.0}};
  for (const auto& p : slip(0.2, 120)) run.push_back(p);
  for (const auto& p : slip(0.2, 190)) run.push_back(p);
  for (const auto& p : slip(0.2, 150)) run.push_back(p);
  const ArrestWatch w = watch(run);
  EXPECT_NEAR(w.displacement(), 12.6, 0.05);
  EXPECT_TRUE(w.arrested()) << "0.2 D slips are not a sustained flow";
  EXPECT_NEAR(t_a(w), 40.0, 0.5) << "the slips do not restart the clock";

  // The same slips ending a window before the end: arrested either way, but t_a is still the stop.
  std::vector<Piece> early{{400, 0.3}, {50, 0.0}};
  for (const auto& p : slip(0.2, 120)) early.push_back(p);
  for (const auto& p : slip(0.2, 410)) early.push_back(p);
  const ArrestWatch e = watch(early);
  EXPECT_TRUE(e.arrested());
  EXPECT_NEAR(t_a(e), 40.0, 0.5) << "the last time X was 0.1 D from its final value is the last slip (t = 58 tau)";
}

TEST(ArrestWatch, APauseThenARestartIsStillFlowing) {
  // Flowing, a pause of 30 tau (longer than the window), then flowing again to the end.
  const ArrestWatch w = watch({{300, 0.3}, {300, 0.0}, {400, 0.3}});
  EXPECT_FALSE(w.arrested());
  // Flowing again, then stopped for good at t = 80 tau of a longer run: the second stop is the arrest.
  ArrestWatch longer(kWindow, 2 * kSteps, kDt);
  longer.start(0.3);
  std::int64_t n = 0;
  for (const auto& p : std::vector<Piece>{{300, 0.3}, {300, 0.0}, {200, 0.3}, {1200, 0.0}})
    for (std::int64_t k = 0; k < p.steps; ++k) longer.add(++n, p.V);
  EXPECT_TRUE(longer.arrested());
  EXPECT_NEAR(longer.arrest_step() * kDt, 80.0, 0.5);
}

TEST(ArrestWatch, APackingThatNeverFlowedArrestedAtZero) {
  // Creep of 0.5 D over the run, never kFlowDistance in a window: never flowed, arrested at t = 0 once the
  // run lasted a window.
  ArrestWatch w(kWindow, kSteps, kDt);
  w.start(0.005);
  for (std::int64_t n = 1; n < kWindow; ++n) w.add(n, 0.005);
  EXPECT_FALSE(w.arrested());
  for (std::int64_t n = kWindow; n <= kSteps; ++n) w.add(n, 0.005);
  EXPECT_TRUE(w.arrested());
  EXPECT_EQ(w.arrest_step(), 0);
}

TEST(ArrestWatch, SparseSamplesAndACheckpointGiveTheSameVerdict) {
  // Sampled every 3 steps (window 192, 64 samples per window); saved and restored half-way.
  constexpr std::int64_t window = 192, steps = 1200;
  ArrestWatch a(window, steps, kDt), b(window, steps, kDt);
  EXPECT_EQ(ArrestWatch::sample_interval(window, steps), 3);
  const auto V = [](std::int64_t n) { return n <= 500 ? 0.3 : (n > 700 && n <= 710 ? 0.25 : 0.0); };
  a.start(V(0));
  b.start(V(0));
  std::string bytes;
  for (std::int64_t n = 1; n <= steps; ++n) {
    a.add(n, V(n));
    b.add(n, V(n));
    if (n == 600) {
      wetgran::engine::StateWriter out;
      b.save(out);
      bytes = out.take();
      b = ArrestWatch(window, steps, kDt);
      wetgran::engine::StateReader in(bytes);
      b.restore(in);
    }
  }
  EXPECT_TRUE(a.arrested());
  EXPECT_EQ(a.arrest_step(), b.arrest_step());
  EXPECT_NEAR(a.arrest_step() * kDt, 50.0, 0.5);
}

}  // namespace
