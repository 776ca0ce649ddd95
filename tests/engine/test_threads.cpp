// Threads inside a run (docs/engine.md, Threads): the team itself (phases, failures, joining), the step on 2
// and 3 threads against the one-thread step (forces, bridges, sums, bit for bit), whole shear and cosine runs
// of every thread count against one thread, bit for bit, short and long, checkpoints resumed with the same
// thread count, the energy ledger, cancellation and the CPU time of every thread.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/block_team.h"
#include "engine/team_barrier.h"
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

// physics(r) without the parameter `threads`.
std::string physics_of_any_threads(const RunResult& r) {
  nlohmann::json j = nlohmann::json::parse(physics(r));
  j["params"].erase("threads");
  return j.dump();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const engine::DiskArray& a, const engine::DiskArray& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}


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

// The team's meeting: nobody leaves before everybody has arrived, and what each did before it is seen by
// all after it; both while the waiting threads spin and when one arrives so late (beyond kSpinTime) that
// the others have gone to sleep.
TEST(Threads, BarrierReleasesNobodyEarlyWhetherTheOthersSpinOrSleep) {
  constexpr int kThreads = 3, kRounds = 400;
  engine::TeamBarrier barrier(kThreads);
  std::vector<int> wrote(kThreads * kRounds, 0);  // plain ints: the barrier orders them
  std::atomic<int> errors{0};
  auto work = [&](int t) {
    for (int r = 0; r < kRounds; ++r) {
      if (r % 100 == 7 && t == r % kThreads) std::this_thread::sleep_for(3 * engine::TeamBarrier::kSpinTime);
      wrote[r * kThreads + t] = r + 1;
      barrier.arrive_and_wait();
      for (int s = 0; s < kThreads; ++s)
        if (wrote[r * kThreads + s] != r + 1) ++errors;
      barrier.arrive_and_wait();  // nobody writes the next round before all have read this one
    }
  };
  std::vector<std::thread> others;
  for (int t = 1; t < kThreads; ++t) others.emplace_back(work, t);
  work(0);
  for (auto& o : others) o.join();
  EXPECT_EQ(errors.load(), 0);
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

TEST(Threads, SweepForcesBridgesAndSumsAreTheBitsOfOneThread) {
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
      // The summation order does not depend on the threads (summation_order.h): every number is the same.
      ASSERT_TRUE(same_bits(a.sums.wxx, b.sums.wxx)) << a.sums.wxx << " " << b.sums.wxx << " step " << n;
      ASSERT_TRUE(same_bits(a.sums.wxy, b.sums.wxy)) << a.sums.wxy << " " << b.sums.wxy << " step " << n;
      ASSERT_TRUE(same_bits(a.sums.wyy, b.sums.wyy)) << a.sums.wyy << " " << b.sums.wyy << " step " << n;
      ASSERT_EQ(w.one.nl.bridged, w.many.nl.bridged) << "step " << n;
      ASSERT_TRUE(same_bits(w.one.p.fx, w.many.p.fx)) << "step " << n;
      ASSERT_TRUE(same_bits(w.one.p.fy, w.many.p.fy)) << "step " << n;
      ASSERT_TRUE(same_bits(w.one.p.x, w.many.p.x)) << "step " << n;
      ASSERT_TRUE(same_bits(w.one.p.vy, w.many.p.vy)) << "step " << n;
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

TEST(Threads, RunsOfEveryThreadCountAreTheOneThreadRun) {
  // A short shear run (0.5 tau, ~390 steps) at L = 40 and a cosine run: 2 and 3 threads give one thread's
  // result bit for bit (forces, stripe sums and field sums are summed in an order that does not depend on the
  // threads), apart from the parameter `threads` itself.
  for (bool cosine : {false, true}) {
    const RunResult r1 = run_simulation(cosine ? cosine_run(1) : shear_run(40, 0.05, 1));
    ASSERT_EQ(r1.status, RunStatus::Ok) << r1.error;
    for (int threads : {2, 3}) {
      const RunResult a = run_simulation(cosine ? cosine_run(threads) : shear_run(40, 0.05, threads));
      ASSERT_EQ(a.status, RunStatus::Ok) << a.error;
      EXPECT_EQ(physics_of_any_threads(a), physics_of_any_threads(r1))
          << threads << " threads" << (cosine ? ", cosine" : ", shear");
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

TEST(Threads, LongRunsOfOneAndTwoThreadsAreTheSameRun) {
  // Strain 1.5 (15 tau) at L = 40: long past the few tau after which trajectories that differ in the last bits
  // part, so this fails if any sum of the step depended on the threads.
  for (std::uint64_t seed : {11, 12}) {
    const RunResult a = run_simulation(shear_run(40, 1.5, 1, seed));
    const RunResult b = run_simulation(shear_run(40, 1.5, 2, seed));
    ASSERT_EQ(a.status, RunStatus::Ok) << a.error;
    ASSERT_EQ(b.status, RunStatus::Ok) << b.error;
    EXPECT_EQ(physics_of_any_threads(a), physics_of_any_threads(b)) << "seed " << seed;
  }
}

TEST(Threads, EnergyLedgerHoldsOnTwoThreads) {
  const RunResult r = run_simulation(shear_run(40, 0.5, 2, 5));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  EXPECT_LT(r.summary.energy_error_max, 5e-3);
  ASSERT_TRUE(r.summary.energy_balance_residual.has_value());
  EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 0.02);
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
