// The critical-force study's planner on synthetic verdicts: a model packing whose trajectories arrest below
// their own critical force after a delay that grows near it; the planner's runs are "computed" by that model
// (an extension continues its parent's trajectory) until it stops. Also the verdict rules, the estimate's
// error and the survival curves.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/critical_force.h"
#include "wetgran/analysis/critical_study_planner.h"
#include "wetgran/analysis/critical_survival.h"

namespace wa = wetgran::analysis;

namespace {

constexpr double kWindow = 10;  // arrest window (tau)

// A trajectory at force F of seed s arrests when F < fc(s), at hold time delay(F, fc) (tau).
struct Model {
  std::function<double(std::uint64_t)> fc = [](std::uint64_t) { return 0.05; };
  std::function<double(double, double)> delay = [](double F, double fc) { return 5 * fc / (fc - F); };
  double ramp_arrest_force = 0.03;
  double cpu_per_tau = 0.01;
};

wa::CriticalPlanInput base_input(double budget = 1e6) {
  wa::CriticalPlanInput in;
  in.target_rel_width = 0.1;
  in.seeds = 3;
  in.first_seed = 1;
  in.hold_time = 40;
  in.hold_max = 1e5;
  in.hold_ramp_time = 5;
  in.arrest_window = kWindow;
  in.force_max = 0.2;
  in.budget_left = budget;
  in.ramp_cpu = 1;
  in.cpu_per_tau = 0.01;
  return in;
}

wa::CriticalHeldRun computed(const Model& m, std::string id, double F, std::uint64_t seed, double hold) {
  wa::CriticalHeldRun r;
  r.id = std::move(id);
  r.force = F;
  r.seed = seed;
  r.hold = hold;
  r.finished = r.ok = true;
  const double fc = m.fc(seed);
  if (F < fc) {
    const double t = m.delay(F, fc);
    if (t + kWindow <= hold) {
      r.arrested = true;
      r.arrest_time = t;
    }
  }
  r.cpu_seconds = m.cpu_per_tau * (5 + hold);
  return r;
}

// A finished held run (or one in flight) as the planner reads it.
wa::CriticalHeldRun held_run(const char* id, double F, std::uint64_t seed, double hold, bool finished = true,
                             bool arrested = false, double arrest_time = std::nan("")) {
  wa::CriticalHeldRun r;
  r.id = id;
  r.force = F;
  r.seed = seed;
  r.hold = hold;
  r.finished = r.ok = finished;
  r.arrested = arrested;
  r.arrest_time = arrest_time;
  return r;
}

struct Outcome {
  wa::CriticalPlan plan;
  wa::CriticalPlanInput in;
  int extensions = 0, passes = 0;
  double spent = 0;
};

// Plans, computes the batch with the model, and plans again until a verdict.
Outcome run_study(const Model& m, wa::CriticalPlanInput in, double budget) {
  Outcome o;
  int next_id = 0;
  for (; o.passes < 200; ++o.passes) {
    in.budget_left = budget - o.spent;
    o.plan = wa::plan_critical_study(in);
    if (o.plan.verdict != wa::CriticalVerdict::Running) break;
    EXPECT_FALSE(o.plan.actions.empty()) << o.plan.reason;
    for (const auto& a : o.plan.actions) {
      const std::string id = std::to_string(next_id++);
      if (a.kind == wa::CriticalActionKind::Ramp) {
        wa::CriticalRamp r;
        r.id = id;
        r.finished = r.ok = r.arrested = true;
        r.arrest_time = 100;
        r.arrest_force = m.ramp_arrest_force;
        r.cpu_seconds = 1;
        in.ramp = r;
        o.spent += 1;
        continue;
      }
      wa::CriticalHeldRun r = computed(m, id, a.force, a.seed, a.hold);
      if (a.kind == wa::CriticalActionKind::Extend) {
        ++o.extensions;
        // The parent is the trajectory's newest run, and the extension continues it: counted once.
        const auto parent = std::find_if(in.held.begin(), in.held.end(), [&](auto& h) { return h.id == a.parent; });
        EXPECT_NE(parent, in.held.end());
        EXPECT_EQ(parent->force, a.force);
        EXPECT_EQ(parent->seed, a.seed);
        EXPECT_GT(a.hold, parent->hold);
        EXPECT_FALSE(parent->arrested) << "only a flowing run is extended";
        o.spent += r.cpu_seconds - parent->cpu_seconds;
      } else {
        o.spent += r.cpu_seconds;
      }
      in.held.push_back(r);
    }
  }
  o.in = in;
  return o;
}

}  // namespace

TEST(CriticalStudyPlanner, StartsWithTheRangeRampThenItsBracket) {
  auto in = base_input();
  auto p = wa::plan_critical_study(in);
  ASSERT_EQ(p.verdict, wa::CriticalVerdict::Running);
  ASSERT_EQ(p.actions.size(), 1u);
  EXPECT_EQ(p.actions[0].kind, wa::CriticalActionKind::Ramp);

  wa::CriticalRamp ramp{"ramp", true, true, "", true, 120, 0.03, 1};
  in.ramp = ramp;
  p = wa::plan_critical_study(in);
  ASSERT_EQ(p.actions.size(), 2u);
  EXPECT_DOUBLE_EQ(p.actions[0].force, 0.03);
  EXPECT_DOUBLE_EQ(p.actions[1].force, 0.09);  // kCriticalUpperFactor x the ramp's arrest force
  EXPECT_EQ(p.actions[1].hold, in.hold_time);
  EXPECT_NEAR(p.actions[0].expected_cpu, 0.01 * (5 + 40), 1e-12);  // the cost model's rate before a run ends

  // The upper end is capped at the held runs' force_start.
  in.ramp->arrest_force = 0.1;
  p = wa::plan_critical_study(in);
  EXPECT_DOUBLE_EQ(p.actions[1].force, 0.2);

  // A run in flight: the plan waits.
  in.held.push_back(held_run("h", 0.1, 1, 40, false));
  p = wa::plan_critical_study(in);
  EXPECT_EQ(p.verdict, wa::CriticalVerdict::Running);
  EXPECT_TRUE(p.actions.empty());
  EXPECT_NE(p.reason.find("in flight"), std::string::npos) << p.reason;
}

TEST(CriticalStudyPlanner, RampsThatCannotSetABracketAreOutOfReach) {
  auto in = base_input();
  in.ramp = wa::CriticalRamp{"ramp", true, true, "", true, 0, 0.2, 1};  // arrested at t = 0: never flowed
  auto p = wa::plan_critical_study(in);
  EXPECT_EQ(p.verdict, wa::CriticalVerdict::OutOfReach);
  EXPECT_NE(p.reason.find("never flowed"), std::string::npos) << p.reason;
  in.ramp = wa::CriticalRamp{"ramp", true, true, "", false};
  p = wa::plan_critical_study(in);
  EXPECT_EQ(p.verdict, wa::CriticalVerdict::OutOfReach);
  EXPECT_NE(p.reason.find("ramp_time"), std::string::npos) << p.reason;
  in.ramp = wa::CriticalRamp{"ramp", true, false, "energy ledger"};
  p = wa::plan_critical_study(in);
  EXPECT_EQ(p.verdict, wa::CriticalVerdict::OutOfReach);
  EXPECT_NE(p.reason.find("energy ledger"), std::string::npos) << p.reason;
}

TEST(CriticalStudyPlanner, ConvergesOnTheModelsCriticalForce) {
  Model m;
  const Outcome o = run_study(m, base_input(), 1e6);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::Met) << o.plan.reason;
  const auto& e = o.plan.estimate;
  ASSERT_TRUE(e.defined);
  // The model's verdicts at the converged hold: the lower end arrests within it, the upper end flows (the
  // arrest delay diverges at F_c, so a finite hold puts the upper end a little below F_c).
  EXPECT_LT(e.lo, 0.05);
  EXPECT_LE(m.delay(e.lo, 0.05) + kWindow, e.hold);
  EXPECT_TRUE(e.hi >= 0.05 || m.delay(e.hi, 0.05) + kWindow > e.hold);
  EXPECT_GT(e.hi, 0.045);
  EXPECT_LE(e.rel_width, 0.1);
  EXPECT_GE(e.hold, 2 * 40.0);  // the hold was doubled once at least
  EXPECT_GT(o.extensions, 0);
  EXPECT_EQ(e.seed_scatter, 0);  // every seed has the same F_c
  EXPECT_NEAR(e.F_c_err, e.half_width, 1e-15);
  // seeds at both ends
  int at_lo = 0, at_hi = 0;
  std::map<std::pair<double, std::uint64_t>, int> trajectories;
  for (const auto& r : o.in.held) trajectories[{r.force, r.seed}]++;
  for (const auto& [k, _] : trajectories) {
    at_lo += k.first == e.lo;
    at_hi += k.first == e.hi;
  }
  EXPECT_EQ(at_lo, 3);
  EXPECT_EQ(at_hi, 3);
}

// Arrests that take longer than the first hold near F_c: at hold 40 the forces just below F_c still flow, so
// the first bracket sits too low; doubling the hold moves it up until the verdicts stop changing.
TEST(CriticalStudyPlanner, SlowArrestsDoubleTheHoldUntilVerdictsSettle) {
  Model m;
  m.delay = [](double F, double fc) { return 20 * fc / (fc - F); };  // 60 tau at 0.75 F_c, 200 tau at 0.9 F_c
  const Outcome o = run_study(m, base_input(), 1e6);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::Met) << o.plan.reason;
  const auto& e = o.plan.estimate;
  EXPECT_GE(e.hold, 160.0);
  EXPECT_LT(e.lo, 0.05);
  EXPECT_GE(e.hi * (1 + 1e-12), e.lo);
  // At the converged hold, the lower end's arrests all happen within it.
  for (const auto& r : o.in.held)
    if (r.force == e.lo && r.hold >= e.hold) {
      EXPECT_TRUE(r.arrested);
    }
  // The model's own verdict at the final hold brackets the lower end: it arrests there.
  EXPECT_LE(m.delay(e.lo, 0.05) + kWindow, e.hold);
}

TEST(CriticalStudyPlanner, SeedScatterWidensTheError) {
  Model m;
  m.fc = [](std::uint64_t s) { return 0.04 + 0.005 * double(s % 3); };
  const Outcome o = run_study(m, base_input(), 1e6);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::Met) << o.plan.reason;
  const auto& e = o.plan.estimate;
  EXPECT_GE(e.seeds_used, 2);
  EXPECT_GT(e.F_c_err, e.half_width);
  // The seeds' part carries the Student-t factor of their count (aggregate.h).
  const double t = wa::student_t_factor(e.seeds_used);
  EXPECT_GT(t, 1.0);
  EXPECT_NEAR(e.F_c_err * e.F_c_err,
              e.half_width * e.half_width + t * t * e.seed_scatter * e.seed_scatter / e.seeds_used, 1e-15);
}

// The service's sustained reading of the study's runs, read as cosine digests (every critical-force answer
// reads F_c so), is the study's own estimate: one rule (held_bracket.h).
TEST(CriticalStudyPlanner, TheSustainedReadingOfTheStudysRunsIsItsEstimate) {
  Model m;
  m.fc = [](std::uint64_t s) { return 0.04 + 0.005 * double(s % 3); };
  const Outcome o = run_study(m, base_input(), 1e6);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::Met) << o.plan.reason;
  const auto& e = o.plan.estimate;
  std::vector<wa::CosineDigest> digests;
  for (const auto& r : o.in.held) {
    wa::CosineDigest d;
    d.id = r.id;
    d.seed = r.seed;
    d.phi = 0.7, d.eps = 0.01, d.L = 18;
    d.force_amplitude = r.force;
    d.force_start = 0.2;
    d.ramp_time = 5;  // base_input's hold_ramp_time
    d.time = 5 + r.hold;
    d.arrested = r.arrested;
    if (r.arrested) d.arrest_time = 5 + r.arrest_time;
    digests.push_back(d);
  }
  const wa::SustainedForce s = wa::sustained_force(digests);
  EXPECT_EQ(s.F_low, e.lo);
  EXPECT_EQ(s.F_high, e.hi);
  EXPECT_EQ(s.F_c, e.F_c);
  EXPECT_EQ(s.F_c_err, e.F_c_err);
  EXPECT_EQ(s.hold, e.hold);
  EXPECT_EQ(s.seeds, e.seeds_used);
  EXPECT_EQ(s.runs, int(o.in.held.size()));
}

TEST(CriticalStudyPlanner, ASmallBudgetIsSpent) {
  Model m;
  const Outcome o = run_study(m, base_input(), 3);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::BudgetSpent) << o.plan.reason;
  EXPECT_LE(o.spent, 3 + 1e-12);  // no batch is submitted that the budget left does not pay
}

TEST(CriticalStudyPlanner, EveryForceArrestingIsOutOfReach) {
  Model m;
  m.fc = [](std::uint64_t) { return 10.0; };  // far above force_max
  m.delay = [](double, double) { return 1.0; };
  const Outcome o = run_study(m, base_input(), 1e6);
  ASSERT_EQ(o.plan.verdict, wa::CriticalVerdict::OutOfReach) << o.plan.reason;
  EXPECT_NE(o.plan.reason.find("force_start"), std::string::npos) << o.plan.reason;
}

TEST(CriticalStudyPlanner, VerdictsAtAHoldFollowTheTrajectory) {
  std::vector<wa::CriticalHeldRun> held;
  held.push_back(held_run("a", 0.05, 1, 40, true, false));           // flowing at 40
  held.push_back(held_run("b", 0.05, 1, 80, true, true, 45));        // the extension: arrested at 45
  held.push_back(held_run("c", 0.04, 2, 40, true, true, 12));        // arrested at 12 within 40
  held.push_back(held_run("d", 0.06, 3, 40, false));                          // in flight
  EXPECT_EQ(wa::hold_verdict(held, 0.05, 1, 40, kWindow), wa::HoldVerdict::Flowing);
  EXPECT_EQ(wa::hold_verdict(held, 0.05, 1, 80, kWindow), wa::HoldVerdict::Arrested);
  // Read from the longer run: arrested by 60 (45 + the window), not by 50.
  EXPECT_EQ(wa::hold_verdict(held, 0.05, 1, 60, kWindow), wa::HoldVerdict::Arrested);
  EXPECT_EQ(wa::hold_verdict(held, 0.05, 1, 50, kWindow), wa::HoldVerdict::Flowing);
  EXPECT_EQ(wa::hold_verdict(held, 0.05, 1, 160, kWindow), wa::HoldVerdict::Arrested);  // stays arrested
  held.push_back(held_run("e", 0.06, 4, 40, true, false));
  EXPECT_EQ(wa::hold_verdict(held, 0.06, 4, 80, kWindow), wa::HoldVerdict::Unknown);  // flowing at 40: not known
  EXPECT_EQ(wa::hold_verdict(held, 0.04, 2, 160, kWindow), wa::HoldVerdict::Arrested);  // stays arrested
  EXPECT_EQ(wa::hold_verdict(held, 0.06, 3, 40, kWindow), wa::HoldVerdict::Unknown);
}

TEST(CriticalSurvival, FractionFlowingAgainstTime) {
  std::vector<wa::CriticalHeldRun> held;
  held.push_back(held_run("a", 0.05, 1, 40, true, false));
  held.push_back(held_run("a2", 0.05, 1, 80, true, true, 60));  // the trajectory's newest run
  held.push_back(held_run("b", 0.05, 2, 80, true, true, 20));
  held.push_back(held_run("c", 0.05, 3, 80, true, false));
  held.push_back(held_run("d", 0.05, 4, 80, true, true, 20));
  held.push_back(held_run("e", 0.07, 1, 40, true, false));
  held.push_back(held_run("f", 0.07, 2, 40, false));  // in flight: not read
  const auto curves = wa::survival_curves(held);
  ASSERT_EQ(curves.size(), 2u);
  const auto& s = curves[0];
  EXPECT_EQ(s.force, 0.05);
  EXPECT_EQ(s.trajectories, 4);
  EXPECT_EQ(s.observed_to, 80);
  ASSERT_EQ(s.curve.size(), 4u);
  EXPECT_EQ(s.curve[0].time, 0);
  EXPECT_EQ(s.curve[0].flowing, 1);
  EXPECT_EQ(s.curve[1].time, 20);
  EXPECT_EQ(s.curve[1].flowing, 0.5);
  EXPECT_EQ(s.curve[2].time, 60);
  EXPECT_EQ(s.curve[2].flowing, 0.25);
  EXPECT_EQ(s.curve[3].time, 80);
  EXPECT_EQ(s.curve[3].flowing, 0.25);
  EXPECT_EQ(curves[1].trajectories, 1);
  EXPECT_EQ(curves[1].curve.back().flowing, 1);
}
