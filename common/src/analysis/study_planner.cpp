#include "wetgran/analysis/study_planner.h"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "analysis/text.h"
#include "wetgran/analysis/flow_curve_fit.h"

namespace wetgran::analysis {

using text::number;

double StudyTarget::absolute(double sigma_a) const {
  return kind == StudyTargetKind::Relative ? value * std::abs(sigma_a) : value;
}

const char* to_string(StudyActionKind k) { return k == StudyActionKind::Seed ? "seed" : "new_rate"; }

const char* to_string(StudyStrategy s) { return s == StudyStrategy::Uniform ? "uniform" : "planned"; }

std::optional<StudyStrategy> study_strategy_from_string(std::string_view s) {
  if (s == "planned") return StudyStrategy::Planned;
  if (s == "uniform") return StudyStrategy::Uniform;
  return std::nullopt;
}

namespace {

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

// One rate of a (possibly hypothetical) design: what the fit's design matrix needs.
struct DesignRate {
  double shear_rate = 0;
  double mean = 0;  // the rate mean, or the model's value at a rate not measured yet (F_c/D)
  int runs = 0;     // runs with values
  int pending = 0;  // runs in flight
};

// var(a) of the weighted fit a + b gd^2 over the design, with var(m_i) = s2 m_i^2 / n_i; NaN when the
// design cannot be fitted (fewer than 2 rates).
double var_a_of(const std::vector<DesignRate>& design, double s2) {
  FlowCurve c;
  for (const auto& r : design) {
    if (r.runs < 1 || !(r.mean > 0)) continue;
    c.shear_rate.push_back(r.shear_rate);
    c.value.push_back(r.mean);
    c.err.push_back(std::sqrt(s2) * r.mean / std::sqrt(double(r.runs)));
  }
  if (c.size() < 2) return std::nan("");
  return fit_quadratic(c).var_a;
}

// Measured facts of one rate: its cost per run and the fraction of its runs that gave a value.
struct RateCost {
  double shear_rate = 0;
  int finished = 0, with_value = 0;
  double cpu_per_run = 0;  // s
  double yield() const { return finished > 0 ? double(with_value) / finished : 0; }
};

std::vector<RateCost> costs_of(const std::vector<StudyRate>& rates) {
  std::vector<RateCost> out;
  for (const auto& r : rates) {
    if (r.cpu_seconds.empty()) continue;
    out.push_back({r.shear_rate, int(r.cpu_seconds.size()), int(r.values.size()), mean(r.cpu_seconds)});
  }
  return out;
}

const RateCost* cost_at(const std::vector<RateCost>& costs, double rate) {
  for (const auto& c : costs)
    if (c.shear_rate == rate) return &c;
  return nullptr;
}

// The measured rate nearest to `rate` (in log shear rate) among those whose runs gave values.
const RateCost* nearest_measured(const std::vector<RateCost>& costs, double rate) {
  const RateCost* best = nullptr;
  for (const auto& c : costs) {
    if (c.with_value == 0) continue;
    if (!best || std::abs(std::log(c.shear_rate / rate)) < std::abs(std::log(best->shear_rate / rate))) best = &c;
  }
  return best;
}

std::string err_text(double e) { return number(e); }

// A rate that can enter the fit: runs with values and a positive mean.
bool usable_rate(const DesignRate& r) { return r.runs >= 1 && r.mean > 0; }

// A rate whose first kStudyMinRunsPerRate finished runs all lacked values: the filter rejects it.
bool is_dead(const DesignRate& r, const std::vector<RateCost>& costs) {
  const RateCost* c = cost_at(costs, r.shear_rate);
  return r.runs == 0 && c && c->finished >= kStudyMinRunsPerRate;
}

// The rates of the design that enter the fit, with their runs in flight counted as if they gave values at
// the rate mean: where the planned batch starts.
std::vector<DesignRate> fitted_state(const std::vector<DesignRate>& design) {
  std::vector<DesignRate> state;
  for (const auto& r : design)
    if (usable_rate(r)) {
      state.push_back(r);
      state.back().runs += r.pending;
    }
  return state;
}

// One step of the planned batch: the design as it is after the actions picked so far and its var(sigma_a).
struct PlannedStep {
  const std::vector<DesignRate>& state;
  double s2 = 0;        // the relative variance of a run's value
  double t = 0;         // the t factor of the error
  double var_now = 0;   // var(sigma_a) of `state`
  bool sparse = false;  // a rate of `state` has fewer than kStudyMinRunsPerRate runs
};

// An action the step could take, with the design after it.
struct Candidate {
  StudyAction action;
  std::vector<DesignRate> after;
};

// `runs` more runs at `rate` (a rate of the design, or a new one whose mean the model gives), scored by the
// drop of var(sigma_a) per CPU second; none when the design after it cannot be fitted.
std::optional<Candidate> candidate(const PlannedStep& step, StudyActionKind kind, double rate, double mean_value,
                                   int runs, double cpu_per_run, std::string why) {
  std::vector<DesignRate> next = step.state;
  auto it = std::find_if(next.begin(), next.end(), [&](auto& r) { return r.shear_rate == rate; });
  if (it == next.end()) {
    next.push_back({rate, mean_value, runs});
    std::sort(next.begin(), next.end(), [](auto& x, auto& y) { return x.shear_rate < y.shear_rate; });
  } else {
    it->runs += runs;
  }
  const double var_next = var_a_of(next, step.s2);
  if (!std::isfinite(var_next)) return std::nullopt;
  StudyAction a;
  a.kind = kind;
  a.shear_rate = rate;
  a.runs = runs;
  a.expected_cpu = cpu_per_run * runs;
  a.predicted_err = step.t * std::sqrt(var_next);
  a.score = a.expected_cpu > 0 ? (step.var_now - var_next) / a.expected_cpu : 0;
  a.reason = std::move(why) + ": sigma_a_err " + err_text(step.t * std::sqrt(step.var_now)) + " -> " +
             err_text(a.predicted_err) + " predicted for " + number(a.expected_cpu) + " CPU s";
  return Candidate{std::move(a), std::move(next)};
}

// One more seed at a rate of the fit; while a rate still needs runs, only such rates.
void seed_candidates(const PlannedStep& step, const std::vector<RateCost>& costs, std::vector<Candidate>& out) {
  for (const auto& r : step.state) {
    const RateCost* c = cost_at(costs, r.shear_rate);
    const RateCost* ref = c && c->with_value > 0 ? c : nearest_measured(costs, r.shear_rate);
    if (!ref) continue;
    const double per_value = ref->cpu_per_run * (ref->shear_rate / r.shear_rate) / ref->yield();
    if (step.sparse && r.runs >= kStudyMinRunsPerRate) continue;
    auto cand = candidate(step, StudyActionKind::Seed, r.shear_rate, r.mean, 1, per_value,
                          step.sparse ? "one more seed at shear rate " + number(r.shear_rate) +
                                            " (every rate of the fit needs " + std::to_string(kStudyMinRunsPerRate) +
                                            " runs)"
                                      : "one more seed at shear rate " + number(r.shear_rate));
    if (cand) out.push_back(std::move(*cand));
  }
}

// New rates: below the lowest (where the offset is pinned), and between neighbours (the curvature), each
// with kStudyMinRunsPerRate seeds at the model's value.
void new_rate_candidates(const PlannedStep& step, const StudyPlanInput& in, const StudyEstimate& est,
                         const std::vector<RateCost>& costs, std::vector<Candidate>& out) {
  const std::vector<DesignRate>& state = step.state;
  const auto model = [&](double rate) { return est.sigma_a + est.b * rate * rate; };
  std::vector<std::pair<double, std::string>> new_rates;
  const DesignRate& low = state.front();
  const RateCost* low_cost = cost_at(costs, low.shear_rate);
  const bool low_accepts = !low_cost || low_cost->yield() >= 0.5;
  const double below = low.shear_rate / kStudyLowerRateFactor;
  if (below > in.shear_rate_min && low_accepts)
    new_rates.push_back({below, "a new shear rate " + number(below) + " below the lowest (" +
                                    std::to_string(kStudyMinRunsPerRate) + " seeds)"});
  for (std::size_t i = 0; i + 1 < state.size(); ++i) {
    const double mid = std::sqrt(state[i].shear_rate * state[i + 1].shear_rate);
    new_rates.push_back({mid, "a new shear rate " + number(mid) + " between " + number(state[i].shear_rate) +
                                  " and " + number(state[i + 1].shear_rate) + " (" +
                                  std::to_string(kStudyMinRunsPerRate) + " seeds)"});
  }
  for (const auto& entry : new_rates) {
    const double rate = entry.first;  // a plain name: lambdas below capture it (clang 14 cannot capture bindings)
    const std::string& why = entry.second;
    if (rate > in.shear_rate_max || cost_at(costs, rate)) continue;  // measured rates are seeds, not new
    if (std::any_of(state.begin(), state.end(), [&](auto& r) { return r.shear_rate == rate; })) continue;
    const RateCost* ref = nearest_measured(costs, rate);
    if (!ref || !(model(rate) > 0)) continue;
    // A run's CPU time scales as strain / shear_rate.
    const double per_value = ref->cpu_per_run * (ref->shear_rate / rate) / ref->yield();
    auto cand = candidate(step, StudyActionKind::NewRate, rate, model(rate), kStudyMinRunsPerRate, per_value,
                          int(state.size()) < 3 ? why + "; the quadratic law's test needs 3 rates" : why);
    if (cand) out.push_back(std::move(*cand));
  }
}

// The index of the best drop of var(sigma_a) per CPU second that the budget still pays (-1: none); when
// `need_rate`, a new rate goes before any seed.
int best_candidate(const std::vector<Candidate>& candidates, double cost_sum, double budget_left, bool need_rate) {
  const bool any_new_rate = std::any_of(candidates.begin(), candidates.end(),
                                        [](auto& c) { return c.action.kind == StudyActionKind::NewRate; });
  int best = -1;
  for (int i = 0; i < int(candidates.size()); ++i) {
    const StudyAction& a = candidates[i].action;
    if (cost_sum + a.expected_cpu > budget_left) continue;
    if (need_rate && a.kind != StudyActionKind::NewRate && any_new_rate) continue;
    if (best < 0 || a.score > candidates[best].action.score) best = i;
  }
  return best;
}

// The planned strategy's batch: greedily, the best action on the design as it will be after the actions
// already picked.
std::vector<StudyAction> planned_batch(const StudyPlanInput& in, const StudyEstimate& est,
                                       const std::vector<DesignRate>& design, const std::vector<RateCost>& costs,
                                       double target_err) {
  std::vector<StudyAction> actions;
  std::vector<DesignRate> state = fitted_state(design);
  double cost_sum = 0;
  int runs_picked = 0;
  while (runs_picked < in.batch) {
    const PlannedStep step{state, est.relative_variance, est.t_factor, var_a_of(state, est.relative_variance),
                           std::any_of(state.begin(), state.end(),
                                       [](auto& r) { return r.runs < kStudyMinRunsPerRate; })};
    if (!step.sparse && int(state.size()) >= 3 && step.t * std::sqrt(step.var_now) <= target_err)
      break;  // enough predicted

    std::vector<Candidate> candidates;
    seed_candidates(step, costs, candidates);
    if (!step.sparse) new_rate_candidates(step, in, est, costs, candidates);
    // With fewer than 3 rates, a new rate first.
    const int best = best_candidate(candidates, cost_sum, in.budget_left, !step.sparse && int(state.size()) < 3);
    if (best < 0) break;
    Candidate& picked = candidates[static_cast<std::size_t>(best)];
    cost_sum += picked.action.expected_cpu;
    runs_picked += picked.action.runs;
    actions.push_back(std::move(picked.action));
    state = std::move(picked.after);
  }
  return actions;
}

// The uniform strategy's batch: one more seed at a time at the rate with the fewest finished runs (the lowest
// rate among equals), over the rates that can still give values, until the batch is full, the budget left
// pays no further run or the predicted error meets the target (as the planned batch stops).
std::vector<StudyAction> uniform_batch(const StudyPlanInput& in, const StudyEstimate& est,
                                       const std::vector<DesignRate>& design, const std::vector<RateCost>& costs,
                                       double target_err) {
  struct Turn {
    DesignRate rate;
    int finished = 0;
    double cpu_per_run = 0;
  };
  std::vector<Turn> turns;
  for (const auto& r : design) {
    if (is_dead(r, costs)) continue;
    const RateCost* c = cost_at(costs, r.shear_rate);
    Turn turn{r, (c ? c->finished : 0) + r.pending, c ? c->cpu_per_run : 0};
    if (usable_rate(turn.rate)) turn.rate.runs += r.pending;  // counted as if they gave values at the rate mean
    turns.push_back(turn);
  }
  const auto state_of = [&] {
    std::vector<DesignRate> state;
    for (const auto& u : turns)
      if (usable_rate(u.rate)) state.push_back(u.rate);
    return state;
  };
  const double s2 = est.relative_variance;
  const double t = est.t_factor;
  std::vector<StudyAction> actions;
  double cost_sum = 0;
  while (int(actions.size()) < in.batch && !turns.empty()) {
    const std::vector<DesignRate> state = state_of();
    const double var_now = var_a_of(state, s2);
    const bool sparse = std::any_of(state.begin(), state.end(), [](auto& r) { return r.runs < kStudyMinRunsPerRate; });
    if (!sparse && int(state.size()) >= 3 && t * std::sqrt(var_now) <= target_err) break;  // enough predicted
    auto next = std::min_element(turns.begin(), turns.end(), [](auto& x, auto& y) { return x.finished < y.finished; });
    if (cost_sum + next->cpu_per_run > in.budget_left) break;
    cost_sum += next->cpu_per_run;
    ++next->finished;
    if (usable_rate(next->rate)) ++next->rate.runs;
    const double var_next = var_a_of(state_of(), s2);
    StudyAction a;
    a.shear_rate = next->rate.shear_rate;
    a.expected_cpu = next->cpu_per_run;
    a.predicted_err = t * std::sqrt(var_next);
    a.score = a.expected_cpu > 0 ? (var_now - var_next) / a.expected_cpu : 0;
    a.reason = "uniform design: one more seed at shear rate " + number(a.shear_rate) + " (round-robin): sigma_a_err " +
               err_text(t * std::sqrt(var_now)) + " -> " + err_text(a.predicted_err) + " predicted for " +
               number(a.expected_cpu) + " CPU s";
    actions.push_back(std::move(a));
  }
  return actions;
}

}  // namespace

StudyEstimate estimate_sigma_a(const std::vector<StudyRate>& input) {
  StudyEstimate e;
  std::vector<const StudyRate*> rates;
  for (const auto& r : input)
    if (!r.values.empty() && mean(r.values) > 0) rates.push_back(&r);
  std::sort(rates.begin(), rates.end(), [](auto* x, auto* y) { return x->shear_rate < y->shear_rate; });
  if (rates.size() < 2) {
    e.note = "the fit needs 2 or more shear rates with values (runs with accepted snapshots and a positive mean)";
    return e;
  }
  double ss = 0;
  int dof = 0;
  for (const StudyRate* r : rates) {
    const double m = mean(r->values);
    for (double x : r->values) ss += (x / m - 1) * (x / m - 1);
    dof += int(r->values.size()) - 1;
  }
  if (dof < 1) {
    e.note = "the pooled variance needs a shear rate with 2 or more runs";
    return e;
  }
  if (!(ss > 0)) {
    e.note = "the runs at every rate have identical values, so there is no spread to weight the fit by";
    return e;
  }
  e.pooled_dof = dof;
  e.relative_variance = ss / dof;
  FlowCurve c;
  for (const StudyRate* r : rates) {
    const double m = mean(r->values);
    c.shear_rate.push_back(r->shear_rate);
    c.value.push_back(m);
    c.err.push_back(std::sqrt(e.relative_variance) * m / std::sqrt(double(r->values.size())));
    e.fitted_rates.push_back(r->shear_rate);
  }
  const LinearFit fit = fit_quadratic(c);
  e.defined = true;
  e.sigma_a = fit.a;
  e.b = fit.b;
  e.sigma_a_se = fit.a_err();
  e.t_factor = boost::math::quantile(boost::math::students_t(dof), 0.5 + kStudyErrorCoverage / 2);
  e.sigma_a_err = e.t_factor * e.sigma_a_se;
  e.chi2 = fit.chi2;
  e.fit_dof = fit.dof;
  if (fit.dof > 0)
    e.p_value = boost::math::cdf(boost::math::complement(boost::math::fisher_f(fit.dof, dof), fit.chi2 / fit.dof));
  return e;
}

namespace {

// The current design: every rate with finished runs (rates whose runs gave no value have runs = 0), by rate.
std::vector<DesignRate> design_of(const std::vector<StudyRate>& rates) {
  std::vector<DesignRate> design;
  for (const auto& r : rates)
    if (!r.cpu_seconds.empty() || !r.values.empty())
      design.push_back({r.shear_rate, r.values.empty() ? 0 : mean(r.values), int(r.values.size()), r.pending});
  std::sort(design.begin(), design.end(), [](auto& x, auto& y) { return x.shear_rate < y.shear_rate; });
  return design;
}

// The plan while there is no estimate: out of reach when fewer than 2 rates can give values, else the rates
// that can still give values filled up to kStudyMinRunsPerRate runs, fewest first.
void plan_without_estimate(const StudyPlanInput& in, const std::vector<DesignRate>& design,
                           const std::vector<RateCost>& costs, StudyPlan& plan) {
  const StudyEstimate& est = plan.estimate;
  int alive = 0;
  std::string dead_rates;
  for (const auto& r : design) {
    if (is_dead(r, costs)) dead_rates += (dead_rates.empty() ? "" : ", ") + number(r.shear_rate);
    else ++alive;
  }
  if (alive < 2 && !dead_rates.empty()) {
    plan.verdict = StudyVerdict::OutOfReach;
    plan.reason = "the filter rejected every snapshot of the runs at shear rate " + dead_rates +
                  ": fewer than 2 shear rates can give values";
    return;
  }
  std::vector<DesignRate> fill;
  for (const auto& r : design)
    if (!is_dead(r, costs)) fill.push_back(r);
  double cost_sum = 0;
  for (int k = 0; k < in.batch; ++k) {
    auto it = std::min_element(fill.begin(), fill.end(), [](auto& x, auto& y) { return x.runs < y.runs; });
    if (it == fill.end() || it->runs >= kStudyMinRunsPerRate + 1) break;
    const RateCost* c = cost_at(costs, it->shear_rate);
    const double cpu = c ? c->cpu_per_run : 0;
    if (cost_sum + cpu > in.budget_left) break;
    cost_sum += cpu;
    StudyAction a;
    a.shear_rate = it->shear_rate;
    a.expected_cpu = cpu;
    a.reason = "no estimate yet (" + est.note + "): one more seed at shear rate " + number(it->shear_rate);
    plan.actions.push_back(a);
    ++it->runs;
  }
  if (plan.actions.empty()) {
    plan.verdict = StudyVerdict::BudgetSpent;
    plan.reason = "no estimate yet and the budget left (" + number(in.budget_left) + " CPU s) pays no further run";
  } else {
    plan.reason = "no estimate yet: " + est.note;
  }
}

// What the estimate says of the design before any run is added.
struct DesignState {
  double target_err = 0;  // the target as an absolute error of sigma_a
  int fitted = 0;         // rates of the fit
  bool all_full = true;   // every rate of the fit has kStudyMinRunsPerRate runs
  bool model_testable = false;
};

// The verdict the estimate reaches on its own (the model rejected, the target met, or out of reach at this
// design), with projected_cpu_to_target; false when the study goes on.
bool estimate_verdict(const StudyPlanInput& in, const DesignState& d, double spent, StudyPlan& plan) {
  const StudyEstimate& est = plan.estimate;
  if (d.all_full && d.model_testable && *est.p_value < kStudyModelPValue) {
    plan.verdict = StudyVerdict::ModelRejected;
    plan.reason = "sigma = a + b*shear_rate^2 does not describe the rates: chi2/dof = " +
                  number(est.chi2 / est.fit_dof) + " (F test p = " + number(*est.p_value) + " < " +
                  number(kStudyModelPValue) + ")";
    return true;
  }
  const double se_target = d.target_err / est.t_factor;
  if (est.sigma_a_se > 0 && se_target > 0)
    plan.projected_cpu_to_target =
        std::max(0.0, spent * (est.sigma_a_se / se_target) * (est.sigma_a_se / se_target) - spent);
  if (est.sigma_a_err <= d.target_err && d.all_full && d.fitted >= 3 && d.model_testable) {
    plan.verdict = StudyVerdict::Met;
    plan.reason = "sigma_a_err " + err_text(est.sigma_a_err) + " <= target " + err_text(d.target_err) + " with " +
                  std::to_string(d.fitted) + " shear rates of " + std::to_string(kStudyMinRunsPerRate) +
                  "+ runs each, and the quadratic law holds (F test p = " + number(*est.p_value) + ")";
    plan.projected_cpu_to_target = 0;
    return true;
  }
  if (d.all_full && d.fitted >= 3 && plan.projected_cpu_to_target && *plan.projected_cpu_to_target > in.budget_left) {
    plan.verdict = StudyVerdict::OutOfReach;
    plan.reason = "at this design the target needs about " + number(*plan.projected_cpu_to_target) +
                  " more CPU s (sigma_a_err falls as 1/sqrt(CPU)), more than the " + number(in.budget_left) +
                  " CPU s left";
    return true;
  }
  return false;
}

// What the study still lacks, for the reason of a plan that adds runs.
std::string still_missing(const StudyEstimate& est, const DesignState& d) {
  std::string missing;
  if (est.sigma_a_err > d.target_err)
    missing = "sigma_a_err " + err_text(est.sigma_a_err) + " > target " + err_text(d.target_err);
  if (!d.all_full)
    missing += (missing.empty() ? "" : "; ") + std::string("a rate of the fit has fewer than ") +
               std::to_string(kStudyMinRunsPerRate) + " runs";
  if (d.fitted < 3) missing += (missing.empty() ? "" : "; ") + std::string("the fit has fewer than 3 shear rates");
  return missing;
}

// The plan from the finished runs; runs in flight count in the design of the next batch and their expected
// CPU is taken from the budget (plan_study says when that is done).
StudyPlan plan_from(const StudyPlanInput& in) {
  StudyPlan plan;
  plan.estimate = estimate_sigma_a(in.rates);
  const StudyEstimate& est = plan.estimate;
  const std::vector<RateCost> costs = costs_of(in.rates);
  double spent = 0;
  for (const auto& r : in.rates) spent += std::accumulate(r.cpu_seconds.begin(), r.cpu_seconds.end(), 0.0);

  if (!(in.budget_left > 0)) {
    plan.verdict = StudyVerdict::BudgetSpent;
    plan.reason = "the CPU budget is spent (" + number(spent) + " CPU s in the study's runs)";
    return plan;
  }
  const std::vector<DesignRate> design = design_of(in.rates);
  if (!est.defined) {
    plan_without_estimate(in, design, costs, plan);
    return plan;
  }

  DesignState d;
  d.target_err = in.target.absolute(est.sigma_a);
  d.fitted = int(est.fitted_rates.size());
  for (const auto& r : design)
    if (usable_rate(r) && r.runs < kStudyMinRunsPerRate) d.all_full = false;
  d.model_testable = est.p_value.has_value();
  if (estimate_verdict(in, d, spent, plan)) return plan;

  if (in.strategy == StudyStrategy::Uniform &&
      std::count_if(design.begin(), design.end(), [&](auto& r) { return !is_dead(r, costs); }) < 3) {
    plan.verdict = StudyVerdict::OutOfReach;
    plan.reason = "a uniform design adds seeds at its own rates only, and fewer than 3 of them can give values "
                  "(the quadratic law's test needs 3 shear rates)";
    return plan;
  }
  plan.actions = in.strategy == StudyStrategy::Uniform ? uniform_batch(in, est, design, costs, d.target_err)
                                                      : planned_batch(in, est, design, costs, d.target_err);
  if (plan.actions.empty()) {
    plan.verdict = StudyVerdict::BudgetSpent;
    plan.reason = "the budget left (" + number(in.budget_left) + " CPU s) pays no further run";
    return plan;
  }
  plan.reason = still_missing(est, d);
  return plan;
}

}  // namespace

StudyPlan plan_study(const StudyPlanInput& in) {
  if (!(in.target.value > 0) || !std::isfinite(in.target.value))
    throw std::invalid_argument("plan_study: the target must be a positive number");
  if (in.batch < 1) throw std::invalid_argument("plan_study: batch must be 1 or more");
  for (std::size_t i = 0; i < in.rates.size(); ++i)
    for (std::size_t j = i + 1; j < in.rates.size(); ++j)
      if (in.rates[i].shear_rate == in.rates[j].shear_rate)
        throw std::invalid_argument("plan_study: shear rate " + number(in.rates[i].shear_rate) + " is given twice");

  int in_flight = 0;
  double in_flight_cpu = 0;
  bool ready = true;  // every rate with runs, or with runs in flight, has kStudyMinRunsPerRate finished runs
  for (const auto& r : in.rates) {
    if (r.pending < 0) throw std::invalid_argument("plan_study: pending runs must be 0 or more");
    in_flight += r.pending;
    if ((r.pending > 0 || !r.cpu_seconds.empty()) && int(r.cpu_seconds.size()) < kStudyMinRunsPerRate) ready = false;
    if (r.pending > 0 && !r.cpu_seconds.empty()) in_flight_cpu += r.pending * mean(r.cpu_seconds);
  }
  if (in_flight == 0) return plan_from(in);

  // Runs in flight: more runs only alongside a full design (the estimate rests on 3+ runs at every rate), and
  // no verdict until they are finished.
  const auto wait = [&](StudyPlan plan, const std::string& why) {
    plan.verdict = StudyVerdict::Running;
    plan.actions.clear();
    plan.reason = "waiting for the " + std::to_string(in_flight) + " runs in flight (" + why + ")";
    return plan;
  };
  if (!ready) {
    StudyPlan plan;
    plan.estimate = estimate_sigma_a(in.rates);
    return wait(plan, "a rate has fewer than " + std::to_string(kStudyMinRunsPerRate) + " finished runs");
  }
  StudyPlanInput now = in;
  now.budget_left = in.budget_left - in_flight_cpu;
  StudyPlan plan = plan_from(now);
  // A verdict (which comes with no actions) or nothing to add: decided again once the runs in flight are done.
  if (plan.actions.empty()) return wait(plan, "no run to add alongside them");
  return plan;
}

}  // namespace wetgran::analysis
