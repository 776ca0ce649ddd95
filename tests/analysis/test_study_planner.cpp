// The study planner: the pooled-variance fit of sigma_a, the stopping verdicts and the choice of the next runs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wetgran/analysis/study_planner.h"

namespace wa = wetgran::analysis;

namespace {

// n runs at each rate around 0.09 + 6 gd^2 with relative noise `rel`, each costing cpu(gd) = c0 * 0.05 / gd.
std::vector<wa::StudyRate> rates_of(const std::vector<double>& gds, int n, double rel, std::uint64_t seed = 7,
                                    double c0 = 2.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, rel);
  std::vector<wa::StudyRate> out;
  for (double gd : gds) {
    wa::StudyRate r{gd, {}, {}};
    for (int i = 0; i < n; ++i) {
      r.values.push_back((0.09 + 6 * gd * gd) * (1 + g(rng)));
      r.cpu_seconds.push_back(c0 * 0.05 / gd);
    }
    out.push_back(r);
  }
  return out;
}

wa::StudyPlanInput input_of(std::vector<wa::StudyRate> rates, double rel_target, double budget, int batch = 1) {
  wa::StudyPlanInput in;
  in.rates = std::move(rates);
  in.target = {wa::StudyTargetKind::Relative, rel_target};
  in.budget_left = budget;
  in.batch = batch;
  in.shear_rate_min = 0;
  in.shear_rate_max = 10;
  return in;
}

}  // namespace

// The numbers by hand: means, the pooled relative variance, the weighted normal equations and the t factor.
TEST(StudyPlanner, EstimateUsesPooledRelativeVariance) {
  const std::vector<wa::StudyRate> rates = {
      {0.02, {0.090, 0.094, 0.092}, {1, 1, 1}}, {0.05, {0.105, 0.100}, {1, 1}}, {0.1, {0.150}, {1}}};
  const auto e = wa::estimate_sigma_a(rates);
  ASSERT_TRUE(e.defined) << e.note;
  const double m[3] = {0.092, 0.1025, 0.150};
  const int n[3] = {3, 2, 1};
  double ss = 0;
  for (double x : {0.090, 0.094, 0.092}) ss += std::pow(x / m[0] - 1, 2);
  for (double x : {0.105, 0.100}) ss += std::pow(x / m[1] - 1, 2);
  const double s2 = ss / 3;  // dof (3-1) + (2-1) + (1-1)
  EXPECT_EQ(e.pooled_dof, 3);
  EXPECT_NEAR(e.relative_variance, s2, 1e-15);
  double S0 = 0, S1 = 0, S2 = 0, Sy = 0, Sxy = 0;
  const double gd[3] = {0.02, 0.05, 0.1};
  for (int i = 0; i < 3; ++i) {
    const double w = n[i] / (s2 * m[i] * m[i]), x = gd[i] * gd[i];
    S0 += w, S1 += w * x, S2 += w * x * x, Sy += w * m[i], Sxy += w * x * m[i];
  }
  const double det = S0 * S2 - S1 * S1;
  EXPECT_NEAR(e.sigma_a, (S2 * Sy - S1 * Sxy) / det, 1e-12);
  EXPECT_NEAR(e.sigma_a_se, std::sqrt(S2 / det), 1e-12);
  EXPECT_NEAR(e.t_factor, 1.1966, 1e-3);  // Student t, 3 dof, one-sigma coverage
  EXPECT_NEAR(e.sigma_a_err, e.t_factor * e.sigma_a_se, 1e-15);
  EXPECT_EQ(e.fit_dof, 1);
  ASSERT_TRUE(e.p_value);
  EXPECT_GT(*e.p_value, 0);
  EXPECT_LT(*e.p_value, 1);
  EXPECT_EQ(e.fitted_rates.size(), 3u);  // the rate with one run is in the fit
}

TEST(StudyPlanner, EstimateNeedsTwoRatesAndARepeat) {
  EXPECT_FALSE(wa::estimate_sigma_a({{0.02, {0.09, 0.091}, {1, 1}}}).defined);
  EXPECT_FALSE(wa::estimate_sigma_a({{0.02, {0.09}, {1}}, {0.05, {0.1}, {1}}}).defined);
}

TEST(StudyPlanner, LooseTargetIsMet) {
  const auto plan = wa::plan_study(input_of(rates_of({0.02, 0.05, 0.1}, 3, 0.01), 0.2, 1000));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Met) << plan.reason;
  EXPECT_TRUE(plan.actions.empty());
  EXPECT_EQ(*plan.projected_cpu_to_target, 0);
}

// The error is small enough, but a rate of the fit has only 2 runs: the next run goes there.
TEST(StudyPlanner, SparseRateIsFilledBeforeMet) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.01);
  rates[1].values.pop_back();
  rates[1].cpu_seconds.pop_back();
  const auto plan = wa::plan_study(input_of(rates, 0.2, 1000));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running);
  ASSERT_EQ(plan.actions.size(), 1u);
  EXPECT_EQ(plan.actions[0].kind, wa::StudyActionKind::Seed);
  EXPECT_EQ(plan.actions[0].shear_rate, 0.05);
}

TEST(StudyPlanner, ChoosesTheBestDropPerCpuSecond) {
  // Equal costs: the lowest rate pins the offset, so a seed there (or a lower rate) is best.
  auto cheap = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  for (auto& r : cheap)
    for (auto& c : r.cpu_seconds) c = 1;
  auto plan = wa::plan_study(input_of(cheap, 0.001, 1e9));
  ASSERT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  ASSERT_FALSE(plan.actions.empty());
  EXPECT_LE(plan.actions[0].shear_rate, 0.02);
  // The lowest rate 1000 times dearer: no longer worth it.
  auto dear = cheap;
  for (auto& c : dear[0].cpu_seconds) c = 1000;
  plan = wa::plan_study(input_of(dear, 0.001, 1e9));
  ASSERT_FALSE(plan.actions.empty());
  EXPECT_GT(plan.actions[0].shear_rate, 0.02) << plan.actions[0].reason;
  EXPECT_LT(plan.actions[0].predicted_err, plan.estimate.sigma_a_err);
  EXPECT_FALSE(plan.actions[0].reason.empty());
}

// With two rates the quadratic law cannot be tested: a new rate comes first, costed as strain / shear rate.
TEST(StudyPlanner, TwoRatesAskForANewRate) {
  const auto plan = wa::plan_study(input_of(rates_of({0.05, 0.1}, 3, 0.02), 0.02, 1e6));
  ASSERT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  ASSERT_FALSE(plan.actions.empty());
  const auto& a = plan.actions[0];
  EXPECT_EQ(a.kind, wa::StudyActionKind::NewRate);
  EXPECT_EQ(a.runs, wa::kStudyMinRunsPerRate);
  if (a.shear_rate == 0.025) EXPECT_NEAR(a.expected_cpu, 3 * 2.0 * 2, 1e-9);  // 2 s at 0.05, twice that at 0.025
  else EXPECT_NEAR(a.expected_cpu, 3 * 2.0 * 0.05 / a.shear_rate, 1e-9);
}

TEST(StudyPlanner, BatchFillsTheFreeWorkers) {
  const auto plan = wa::plan_study(input_of(rates_of({0.02, 0.05, 0.1}, 3, 0.05), 0.001, 1e9, 4));
  int runs = 0;
  for (const auto& a : plan.actions) runs += a.runs;
  EXPECT_GE(runs, 4);
  EXPECT_LE(runs, 4 + wa::kStudyMinRunsPerRate - 1);
}

TEST(StudyPlanner, BudgetSpent) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  EXPECT_EQ(wa::plan_study(input_of(rates, 0.001, 0)).verdict, wa::StudyVerdict::BudgetSpent);
  // A little budget left but less than any run costs (1 s at 0.1, the cheapest).
  const auto plan = wa::plan_study(input_of(rates, 0.001, 0.5));
  EXPECT_TRUE(plan.verdict == wa::StudyVerdict::BudgetSpent || plan.verdict == wa::StudyVerdict::OutOfReach);
  EXPECT_TRUE(plan.actions.empty());
}

TEST(StudyPlanner, OutOfReach) {
  const auto plan = wa::plan_study(input_of(rates_of({0.02, 0.05, 0.1}, 3, 0.05), 1e-5, 100));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::OutOfReach) << plan.reason;
  ASSERT_TRUE(plan.projected_cpu_to_target);
  EXPECT_GT(*plan.projected_cpu_to_target, 100);
}

// The runs at all but one rate had every snapshot rejected.
TEST(StudyPlanner, FilterRejectsTheLowRates) {
  std::vector<wa::StudyRate> rates = {{0.02, {}, {5, 5, 5}}, {0.05, {}, {2, 2, 2}}, {0.1, {0.15, 0.151, 0.149}, {1, 1, 1}}};
  const auto plan = wa::plan_study(input_of(rates, 0.02, 1000));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::OutOfReach) << plan.reason;
  EXPECT_NE(plan.reason.find("0.02"), std::string::npos);
}

TEST(StudyPlanner, QuadraticLawRejected) {
  // sigma = 0.09 + 100 gd^4 (steep curvature) with 0.1 % noise: a + b gd^2 misses it.
  std::vector<wa::StudyRate> rates;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.001);
  for (double gd : {0.02, 0.05, 0.1, 0.2}) {
    wa::StudyRate r{gd, {}, {}};
    for (int i = 0; i < 3; ++i) {
      r.values.push_back((0.09 + 100 * std::pow(gd, 4)) * (1 + g(rng)));
      r.cpu_seconds.push_back(1);
    }
    rates.push_back(r);
  }
  const auto plan = wa::plan_study(input_of(rates, 0.02, 1000));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::ModelRejected) << plan.reason;
  ASSERT_TRUE(plan.estimate.p_value);
  EXPECT_LT(*plan.estimate.p_value, wa::kStudyModelPValue);
}

TEST(StudyPlanner, NoEstimateFillsTheStartingDesign) {
  // One run each at 0.05 and 0.1 that gave no value (every snapshot rejected, or failed): not yet given up.
  std::vector<wa::StudyRate> rates = {{0.02, {0.09, 0.091}, {1, 1}}, {0.05, {}, {1}}, {0.1, {}, {1}}};
  const auto plan = wa::plan_study(input_of(rates, 0.02, 1000, 2));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running);
  EXPECT_EQ(plan.actions.size(), 2u);
  for (const auto& a : plan.actions) EXPECT_NE(a.shear_rate, 0.02);  // the rates with fewest runs first
}

TEST(StudyPlanner, RefusesBadInput) {
  auto in = input_of(rates_of({0.02, 0.05}, 2, 0.01), 0, 10);
  EXPECT_THROW(wa::plan_study(in), std::invalid_argument);
  in.target.value = 0.02;
  in.batch = 0;
  EXPECT_THROW(wa::plan_study(in), std::invalid_argument);
  in.batch = 1;
  in.rates.push_back(in.rates[0]);
  EXPECT_THROW(wa::plan_study(in), std::invalid_argument);
}

TEST(StudyPlanner, StrategyNames) {
  for (auto s : {wa::StudyStrategy::Planned, wa::StudyStrategy::Uniform})
    EXPECT_EQ(wa::study_strategy_from_string(wa::to_string(s)), s);
  EXPECT_EQ(wa::to_string(wa::StudyStrategy::Uniform), std::string("uniform"));
  EXPECT_FALSE(wa::study_strategy_from_string("Uniform"));
  EXPECT_FALSE(wa::study_strategy_from_string(""));
}

namespace {

wa::StudyPlanInput uniform_input(std::vector<wa::StudyRate> rates, double rel_target, double budget, int batch) {
  auto in = input_of(std::move(rates), rel_target, budget, batch);
  in.strategy = wa::StudyStrategy::Uniform;
  return in;
}

std::vector<double> rates_of_actions(const wa::StudyPlan& plan) {
  std::vector<double> out;
  for (const auto& a : plan.actions) {
    EXPECT_EQ(a.kind, wa::StudyActionKind::Seed) << a.reason;
    EXPECT_EQ(a.runs, 1);
    out.push_back(a.shear_rate);
  }
  return out;
}

}  // namespace

// Where the planner puts every run at or near the lowest rate (equal costs, the offset is pinned there), the uniform
// strategy adds one seed per rate in turn: the fewest finished runs first, the lowest rate among equals.
TEST(StudyPlanner, UniformAddsSeedsRoundRobin) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  for (auto& r : rates)
    for (auto& c : r.cpu_seconds) c = 1;
  const auto planned = wa::plan_study(input_of(rates, 0.001, 1e9, 4));
  ASSERT_FALSE(planned.actions.empty());
  for (const auto& a : planned.actions) EXPECT_LT(a.shear_rate, 0.05) << a.reason;

  auto plan = wa::plan_study(uniform_input(rates, 0.001, 1e9, 4));
  ASSERT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  EXPECT_EQ(rates_of_actions(plan), (std::vector<double>{0.02, 0.05, 0.1, 0.02}));
  for (const auto& a : plan.actions) {
    EXPECT_EQ(a.expected_cpu, 1);
    EXPECT_LT(a.predicted_err, plan.estimate.sigma_a_err);
  }
  // One more run at 0.02 and one that gave no value at 0.1 (both count as finished): 0.05 is next, then 0.02.
  rates[0].values.push_back(rates[0].values[0]);
  rates[0].cpu_seconds.push_back(1);
  rates[2].cpu_seconds.push_back(1);
  plan = wa::plan_study(uniform_input(rates, 0.001, 1e9, 2));
  EXPECT_EQ(rates_of_actions(plan), (std::vector<double>{0.05, 0.02}));
}

// The same stopping rules as the planner: met, out of reach, the budget; a run the budget does not pay is not
// replaced by a cheaper one at another rate.
TEST(StudyPlanner, UniformStopsLikeThePlanner) {
  const auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.01);  // CPU per run: 5, 2, 1 s
  EXPECT_EQ(wa::plan_study(uniform_input(rates, 0.2, 1000, 2)).verdict, wa::StudyVerdict::Met);
  EXPECT_EQ(wa::plan_study(uniform_input(rates, 1e-6, 100, 2)).verdict, wa::StudyVerdict::OutOfReach);
  // A target just below the error (projected within the budget): the next turn is 0.02 at 5 s, more than the
  // 4.5 s left, while a seed at 0.1 (1 s) would fit.
  const auto noisy = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  const auto est = wa::estimate_sigma_a(noisy);
  ASSERT_TRUE(est.defined);
  const double target = 0.95 * est.sigma_a_err / std::abs(est.sigma_a);
  EXPECT_FALSE(wa::plan_study(input_of(noisy, target, 4.5, 2)).actions.empty());
  const auto plan = wa::plan_study(uniform_input(noisy, target, 4.5, 2));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::BudgetSpent) << plan.reason;
  EXPECT_TRUE(plan.actions.empty());
}

// The predicted error meets the target after the first seed: the batch stops there, as the planner's does.
TEST(StudyPlanner, UniformStopsTheBatchWhenThePredictionMeetsTheTarget) {
  const auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  const auto first = wa::plan_study(uniform_input(rates, 0.001, 1e9, 1));
  ASSERT_EQ(first.actions.size(), 1u);
  const double rel_after_one = first.actions[0].predicted_err / std::abs(first.estimate.sigma_a);
  ASSERT_LT(rel_after_one, first.estimate.sigma_a_err / std::abs(first.estimate.sigma_a));
  const auto plan = wa::plan_study(uniform_input(rates, rel_after_one * 1.0001, 1e9, 3));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  EXPECT_EQ(plan.actions.size(), 1u);
}

// A uniform design cannot add a third rate: with a rate the filter rejects, fewer than 3 remain.
TEST(StudyPlanner, UniformNeedsThreeRatesWithValues) {
  auto rates = rates_of({0.05, 0.1}, 3, 0.02);
  auto plan = wa::plan_study(uniform_input(rates, 0.02, 1e6, 2));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::OutOfReach) << plan.reason;
  rates.insert(rates.begin(), wa::StudyRate{0.02, {}, {5, 5, 5}});
  plan = wa::plan_study(uniform_input(rates, 0.02, 1e6, 2));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::OutOfReach) << plan.reason;
  // Not yet given up at 0.02 (2 runs without values): the round-robin goes there first.
  rates[0].cpu_seconds.pop_back();
  plan = wa::plan_study(uniform_input(rates, 0.02, 1e6, 1));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  EXPECT_EQ(rates_of_actions(plan), (std::vector<double>{0.02}));
}

// Runs in flight: nothing is added until every rate has 3 finished runs (the estimate never rests on a rate's
// first runs), and nothing ends while they run.
TEST(StudyPlanner, InFlightRunsWaitForAFullDesign) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  rates[0].values.pop_back();
  rates[0].cpu_seconds.pop_back();
  rates[0].pending = 1;
  ASSERT_TRUE(wa::estimate_sigma_a(rates).defined);
  auto plan = wa::plan_study(input_of(rates, 0.001, 1e9, 1));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running);
  EXPECT_TRUE(plan.actions.empty()) << plan.actions[0].reason;
  EXPECT_NE(plan.reason.find("in flight"), std::string::npos) << plan.reason;
  // A new rate whose runs are all in flight: the same.
  rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  rates.push_back({0.01, {}, {}, 3});
  plan = wa::plan_study(input_of(rates, 0.001, 1e9, 1));
  EXPECT_TRUE(plan.actions.empty());
}

TEST(StudyPlanner, InFlightRunsPostponeTheVerdict) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.01);
  ASSERT_EQ(wa::plan_study(input_of(rates, 0.2, 1000)).verdict, wa::StudyVerdict::Met);
  ASSERT_EQ(wa::plan_study(input_of(rates, 0.001, 0)).verdict, wa::StudyVerdict::BudgetSpent);
  rates[1].pending = 1;
  for (double budget : {1000.0, 0.0}) {
    const auto plan = wa::plan_study(input_of(rates, budget > 0 ? 0.2 : 0.001, budget));
    EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
    EXPECT_TRUE(plan.actions.empty());
  }
}

// Runs in flight count as runs of the design and their expected CPU is taken from the budget.
TEST(StudyPlanner, InFlightRunsCountInTheNextBatch) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);  // CPU per run: 5, 2, 1 s
  rates[0].pending = 1;
  auto plan = wa::plan_study(uniform_input(rates, 0.001, 1e9, 2));
  EXPECT_EQ(rates_of_actions(plan), (std::vector<double>{0.05, 0.1}));
  // A target just below the error and a run in flight at 0.1 (1 s): with 5.5 s left, 4.5 after it, the next
  // turn (0.02, 5 s) is not paid; with 6.5 s it is, and 0.05 after it (2 s more) is not.
  rates[0].pending = 0;
  rates[2].pending = 1;
  const auto est = wa::estimate_sigma_a(rates);
  const double target = 0.95 * est.sigma_a_err / std::abs(est.sigma_a);
  plan = wa::plan_study(uniform_input(rates, target, 5.5, 2));
  EXPECT_EQ(plan.verdict, wa::StudyVerdict::Running) << plan.reason;
  EXPECT_TRUE(plan.actions.empty());
  plan = wa::plan_study(uniform_input(rates, target, 6.5, 2));
  EXPECT_EQ(rates_of_actions(plan), (std::vector<double>{0.02}));
  rates[0].pending = 1;
  rates[2].pending = 0;
  // The planner's prediction includes them: with more runs in flight at a rate, a seed there buys less.
  auto planned = wa::plan_study(input_of(rates, 0.001, 1e9, 1));
  ASSERT_EQ(planned.actions.size(), 1u);
  rates[0].pending = 0;
  const auto without = wa::plan_study(input_of(rates, 0.001, 1e9, 1));
  ASSERT_EQ(without.actions.size(), 1u);
  EXPECT_LT(planned.actions[0].predicted_err, without.actions[0].predicted_err);
}

TEST(StudyPlanner, RefusesNegativePending) {
  auto rates = rates_of({0.02, 0.05, 0.1}, 3, 0.05);
  rates[1].pending = -1;
  EXPECT_THROW(wa::plan_study(input_of(rates, 0.02, 100)), std::invalid_argument);
}
