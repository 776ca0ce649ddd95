// Threads inside a run (docs/engine.md, Threads): the team itself (phases, failures, joining), the step on 2
// and 3 threads against the one-thread step (forces, bridges, counters), whole runs: the same bits on every run
// for a given thread count, close to one thread on a short run, the same statistics over seeds, checkpoints
// resumed with the same thread count, the energy ledger, the cosine protocol, cancellation and the CPU time of
// every thread.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/block_team.h"
#include "engine/time_step.h"
#include "hand_made.h"
#include "result_physics.h"
#include "wetgran/engine.h"

using namespace wetgran;
using wetgran::test::physics;

namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

RunSpec shear_run(double L, double strain, int threads, std::uint64_t seed = 1) {
  RunSpec s = run_spec_from_json({{"phi", 0.8}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", L}, {"seed", seed},
                                  {"strain", strain}, {"strain_skip", strain / 4}, {"snapshots", 5}});
  s.threads = threads;
  s.validate();
  return s;
}

RunSpec cosine_run(int threads) {
  RunSpec s = run_spec_from_json({{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 30.0}, {"seed", 3},
                                  {"force_amplitude", 0.1}, {"time", 3.0}, {"time_skip", 1.0}, {"snapshots", 4}});
  s.threads = threads;
  s.validate();
  return s;
}

bool close_rel(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// The team

TEST(Threads, TeamRunsEveryPhaseOnEveryThreadAfterThePreviousPhase) {
  engine::BlockTeam team(3);
  ASSERT_EQ(team.size(), 3);
  for (int round = 0; round < 50; ++round) {
    std::vector<int> a(3, 0), b(3, -1);
    team.run(2, [&](int t, int phase) {
      if (phase == 0) a[t] = round + t;
      else b[t] = a[0] + a[1] + a[2];  // every thread's phase 0 is done
    });
    for (int t = 0; t < 3; ++t) {
      EXPECT_EQ(a[t], round + t);
      EXPECT_EQ(b[t], 3 * round + 3) << "round " << round << " thread " << t;
    }
  }
}

TEST(Threads, TeamRethrowsAWorkersExceptionSkipsLaterPhasesAndKeepsWorking) {
  engine::BlockTeam team(2);
  std::atomic<int> later{0};
  try {
    team.run(2, [&](int t, int phase) {
      if (phase == 0 && t == 1) throw std::runtime_error("worker broke");
      if (phase == 1) ++later;
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "worker broke");
  }
  EXPECT_EQ(later.load(), 0) << "the phase after the failure must not run";
  // The team still works, and joins on destruction (the test ends).
  std::atomic<int> ran{0};
  team.run(1, [&](int, int) { ++ran; });
  EXPECT_EQ(ran.load(), 2);
  EXPECT_THROW(engine::BlockTeam(0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------------------
// The step on threads against the one-thread step

namespace {

// Two copies of a sheared wet system at L = 40 (N ~ 1,600: 7 list blocks), one stepped on one thread, the other
// on `threads`; before each step the second gets the first's state, so every step compares one force
// evaluation from the same state (the thread buffers live on from step to step, as in a run).
struct Pair {
  wetgran::testing::World one, many;
  explicit Pair(int threads)
      : one(wetgran::testing::sheared_packing(40, 0.8, 0.1, 7), 40, 0.1, 0.05, 1e-3),
        many(wetgran::testing::sheared_packing(40, 0.8, 0.1, 7), 40, 0.1, 0.05, 1e-3) {
    many.dyn.set_threads(threads);
    one.run(300);  // into sheared flow with bridges
  }
  void sync() {
    many.p = one.p;
    many.box = one.box;
    many.nl = one.nl;
    many.n = one.n;
  }
};

}  // namespace

TEST(Threads, SweepForcesBridgesAndCountersEqualOneThread) {
  for (int threads : {2, 3}) {
    Pair w(threads);
    const std::int64_t builds0 = w.one.nl.builds();
    std::int64_t formations = 0, ruptures = 0;
    for (int k = 0; k < 400; ++k) {
      w.sync();
      const bool predict = k % 3 != 0;  // the fused prediction and the separate one (on the team)
      const std::int64_t n = ++w.one.n;
      w.many.n = n;
      const engine::StepReport a = w.one.dyn.step(w.one.p, n, {}, predict);
      const engine::StepReport b = w.many.dyn.step(w.many.p, n, {}, predict);
      ASSERT_TRUE(a.failure.empty()) << a.failure;
      ASSERT_TRUE(b.failure.empty()) << b.failure;
      ASSERT_EQ(a.rebuilt, b.rebuilt);
      formations += a.sums.formations;
      ruptures += a.sums.ruptures;
      ASSERT_EQ(a.sums.formations, b.sums.formations) << "step " << n;
      ASSERT_EQ(a.sums.ruptures, b.sums.ruptures) << "step " << n;
      ASSERT_EQ(a.sums.max_overlap, b.sums.max_overlap) << "step " << n;
      ASSERT_TRUE(close_rel(a.sums.wxx, b.sums.wxx, 1e-12)) << a.sums.wxx << " " << b.sums.wxx;
      ASSERT_TRUE(close_rel(a.sums.wxy, b.sums.wxy, 1e-12)) << a.sums.wxy << " " << b.sums.wxy;
      ASSERT_TRUE(close_rel(a.sums.wyy, b.sums.wyy, 1e-12)) << a.sums.wyy << " " << b.sums.wyy;
      ASSERT_EQ(w.one.nl.bridged, w.many.nl.bridged) << "step " << n;
      if (predict) continue;  // the forces were cleared by the prediction; compare positions then
      // The forces of this evaluation (not cleared without the prediction): per disk within 1e-12 of the
      // largest force (single forces are sums of terms of either sign).
      double fmax = 0;
      for (int i = 0; i < w.one.p.size(); ++i)
        fmax = std::max({fmax, std::abs(w.one.p.fx[i]), std::abs(w.one.p.fy[i])});
      for (int i = 0; i < w.one.p.size(); ++i) {
        ASSERT_LE(std::abs(w.one.p.fx[i] - w.many.p.fx[i]), 1e-12 * fmax) << "disk " << i << " step " << n;
        ASSERT_LE(std::abs(w.one.p.fy[i] - w.many.p.fy[i]), 1e-12 * fmax) << "disk " << i << " step " << n;
      }
      for (int i = 0; i < w.one.p.size(); ++i) {
        ASSERT_NEAR(w.one.p.x[i], w.many.p.x[i], 1e-12) << "disk " << i;
        ASSERT_NEAR(w.one.p.vy[i], w.many.p.vy[i], 1e-12) << "disk " << i;
      }
    }
    EXPECT_GT(w.one.nl.builds(), builds0) << "list builds within the compared steps";
    EXPECT_GT(formations, 0);
    EXPECT_GT(ruptures, 0);
  }
}

TEST(Threads, AnExceptionOnATeamThreadIsTheStepsFailure) {
  wetgran::testing::World w(wetgran::testing::sheared_packing(40, 0.8, 0.1, 7), 40, 0.1, 0.05, 1e-3);
  w.dyn.set_threads(2);
  const engine::Dynamics::ThreadBlockHook hook = [](const engine::Particles&, int, int, int t) {
    if (t == 1) throw std::runtime_error("hook failed on thread 1");
  };
  const engine::StepReport rep = w.dyn.step_on_threads(w.p, 1, hook);
  EXPECT_NE(rep.failure.find("hook failed on thread 1"), std::string::npos) << rep.failure;
  EXPECT_THROW(w.dyn.step(w.p, 2, [](const engine::Particles&, int, int) {}), std::logic_error);
}

// ---------------------------------------------------------------------------------------------------------------
// Whole runs

TEST(Threads, RunsAreBitIdenticalPerThreadCountAndCloseToOneThread) {
  // A short run (0.5 tau, ~390 steps) at L = 40: the trajectories of 1, 2 and 3 threads part only in the last
  // bits, far below 1e-6.
  const RunSpec s1 = shear_run(40, 0.05, 1);
  const RunResult r1 = run_simulation(s1);
  ASSERT_EQ(r1.status, RunStatus::Ok) << r1.error;
  for (int threads : {2, 3}) {
    const RunSpec s = shear_run(40, 0.05, threads);
    const RunResult a = run_simulation(s), b = run_simulation(s);
    ASSERT_EQ(a.status, RunStatus::Ok) << a.error;
    EXPECT_EQ(physics(a), physics(b)) << threads << " threads";
    EXPECT_EQ(a.N, r1.N);
    EXPECT_EQ(a.summary.ruptures, r1.summary.ruptures);
    EXPECT_TRUE(close_rel(a.summary.nu_measured, r1.summary.nu_measured, 1e-6))
        << a.summary.nu_measured << " " << r1.summary.nu_measured;
    EXPECT_TRUE(close_rel(a.summary.stress_mean.xy, r1.summary.stress_mean.xy, 1e-6))
        << a.summary.stress_mean.xy << " " << r1.summary.stress_mean.xy;
    EXPECT_TRUE(close_rel(a.summary.window_stress_mean.xy, r1.summary.window_stress_mean.xy, 1e-6));
    for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
      EXPECT_TRUE(close_rel(a.snapshots[k].stress.xy, r1.snapshots[k].stress.xy, 1e-6)) << "snapshot " << k;
      EXPECT_TRUE(close_rel(a.snapshots[k].energy.kinetic, r1.snapshots[k].energy.kinetic, 1e-6)) << "snapshot " << k;
    }
  }
}

TEST(Threads, CheckpointResumedWithTheSameThreadsEqualsTheUninterruptedRun) {
  for (int threads : {2, 3}) {
    const RunSpec s = shear_run(30, 0.3, threads);  // N ~ 890: 4 list blocks
    std::map<std::int64_t, std::string> kept;
    RunControl c;
    c.checkpoint_every_steps = 1;
    const std::set<std::int64_t> at{1, 100, 777, 1500};
    c.on_checkpoint = [&](std::int64_t step, std::string_view bytes) {
      if (at.count(step)) kept[step] = std::string(bytes);
    };
    const RunResult whole = run_simulation(s, c);
    ASSERT_EQ(whole.status, RunStatus::Ok) << whole.error;
    ASSERT_EQ(kept.size(), at.size());
    for (const auto& [step, bytes] : kept) {
      RunControl r;
      r.resume_from = &bytes;
      const RunResult resumed = run_simulation(s, r);
      ASSERT_EQ(resumed.resumed_at_steps, std::vector<std::int64_t>{step});
      EXPECT_EQ(physics(resumed), physics(whole)) << threads << " threads, resumed at step " << step;
    }
  }
}

TEST(Threads, StatisticsOfOneAndTwoThreadsAgreeOverSeeds) {
  // nu and sigma_xy at L = 40 over 4 seeds each; strain 1.5 (15 tau): the trajectories of 1 and 2 threads part
  // after a few tau, so the two sets are samples of the same statistics, not copies.
  std::map<int, std::vector<double>> nu, sxy;
  for (int threads : {1, 2}) {
    for (std::uint64_t seed = 11; seed <= 14; ++seed) {
      const RunResult r = run_simulation(shear_run(40, 1.5, threads, seed));
      ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
      nu[threads].push_back(r.summary.nu_measured);
      sxy[threads].push_back(r.summary.window_stress_mean.xy);
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / v.size();
    return m;
  };
  auto var_of_mean = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return s / (v.size() - 1) / v.size();
  };
  for (const auto* q : {&nu, &sxy}) {
    const auto& a = q->at(1);
    const auto& b = q->at(2);
    const double err = std::sqrt(var_of_mean(a) + var_of_mean(b));
    EXPECT_LT(std::abs(mean(a) - mean(b)), 3 * err + 1e-3 * std::abs(mean(a)))
        << (q == &nu ? "nu " : "sigma_xy ") << mean(a) << " vs " << mean(b) << " +- " << err;
    EXPECT_NE(a, b) << "the seeds' values must differ between 1 and 2 threads (else the test compares copies)";
  }
}

TEST(Threads, EnergyLedgerHoldsOnTwoThreads) {
  const RunResult r = run_simulation(shear_run(40, 0.5, 2, 5));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  EXPECT_LT(r.summary.energy_error_max, 5e-3);
  ASSERT_TRUE(r.summary.energy_balance_residual.has_value());
  EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 0.02);
}

TEST(Threads, CosineRunOnTwoThreads) {
  const RunResult r1 = run_simulation(cosine_run(1));
  const RunResult a = run_simulation(cosine_run(2)), b = run_simulation(cosine_run(2));
  ASSERT_EQ(r1.status, RunStatus::Ok) << r1.error;
  ASSERT_EQ(a.status, RunStatus::Ok) << a.error;
  EXPECT_EQ(physics(a), physics(b));
  EXPECT_LT(a.summary.energy_error_max, 5e-3);
  ASSERT_EQ(a.snapshots.size(), r1.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    EXPECT_TRUE(close_rel(a.snapshots[k].V, r1.snapshots[k].V, 1e-6)) << a.snapshots[k].V << " " << r1.snapshots[k].V;
    EXPECT_TRUE(close_rel(a.snapshots[k].energy.work, r1.snapshots[k].energy.work, 1e-6)) << "snapshot " << k;
  }
  EXPECT_TRUE(close_rel(a.summary.V_mean, r1.summary.V_mean, 1e-6));
}

TEST(Threads, StopFlagCancelsARunOnTwoThreads) {
  std::atomic<bool> stop{false};
  RunControl c;
  c.stop = &stop;
  c.on_progress = [&](const Progress& p) {
    if (p.fraction > 0.1) stop = true;
  };
  const RunResult r = run_simulation(shear_run(40, 1.0, 2), c);
  EXPECT_EQ(r.status, RunStatus::Cancelled);
  EXPECT_LT(r.steps, 2000);
}

TEST(Threads, CpuSecondsCountEveryThread) {
  // The worker does about half of every step: the run's CPU time is well above the calling thread's own.
  const double c0 = thread_cpu();
  const RunResult r = run_simulation(shear_run(40, 1.0, 2, 9));
  const double own = thread_cpu() - c0;
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  EXPECT_GT(r.cpu_seconds, 1.25 * own) << "run " << r.cpu_seconds << " s, calling thread " << own << " s";
  EXPECT_LT(r.cpu_seconds, 2.5 * own);
}
