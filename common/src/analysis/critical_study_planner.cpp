#include "wetgran/analysis/critical_study_planner.h"

#include "wetgran/analysis/aggregate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "analysis/json_out.h"
#include "analysis/text.h"

namespace wetgran::analysis {

using text::number;

namespace {

class Planner {
 public:
  explicit Planner(const CriticalPlanInput& in) : in_(in) {
    for (const auto& r : in.held) hold_ = std::max(hold_, r.hold);
    if (in.held.empty()) hold_ = in.hold_time;
    double per_tau_sum = 0;
    int per_tau_runs = 0;
    for (const auto& [_, f] : held_forces_at(in.held, hold_, in.arrest_window))
      for (const auto& t : f.trajectories)
        if (t.newest && t.newest->ok) {
          per_tau_sum += t.newest->cpu_seconds / (in.hold_ramp_time + t.newest->hold);
          ++per_tau_runs;
        }
    cpu_per_tau_ = per_tau_runs > 0 ? per_tau_sum / per_tau_runs : in.cpu_per_tau;
  }

  double hold() const { return hold_; }

  CriticalAction new_hold(double force, std::uint64_t seed, double h, std::string why) const {
    CriticalAction a;
    a.kind = CriticalActionKind::Hold;
    a.force = force;
    a.seed = seed;
    a.hold = h;
    a.expected_cpu = cpu_per_tau_ * (in_.hold_ramp_time + h);
    a.reason = std::move(why);
    return a;
  }

  CriticalAction extension(const HeldTrajectory& t, double h, std::string why) const {
    CriticalAction a;
    a.kind = CriticalActionKind::Extend;
    a.force = t.force;
    a.seed = t.seed;
    a.hold = h;
    a.parent = t.newest->id;
    a.expected_cpu = cpu_per_tau_ * (h - t.newest->hold);
    a.reason = std::move(why);
    return a;
  }

  std::uint64_t next_seed(const HeldForce& f) const {
    std::uint64_t next = in_.first_seed;
    for (const auto& t : f.trajectories) next = std::max(next, t.seed + 1);
    return next;
  }

 private:
  const CriticalPlanInput& in_;
  double hold_ = 0;
  double cpu_per_tau_ = 0;
};

std::string force_text(double f) { return "F = " + number(f); }

}  // namespace

CriticalAction range_ramp_action(double force_start, std::uint64_t seed, double expected_cpu) {
  CriticalAction a;
  a.kind = CriticalActionKind::Ramp;
  a.seed = seed;
  a.expected_cpu = expected_cpu;
  a.reason = "a decreasing ramp from " + force_text(force_start) + " to 0 sets the starting bracket";
  return a;
}

CriticalPlan plan_critical_study(const CriticalPlanInput& in) {
  if (!(in.target_rel_width > 0) || !std::isfinite(in.target_rel_width))
    throw std::invalid_argument("plan_critical_study: the target width must be a positive number");
  if (!(in.hold_time > 0)) throw std::invalid_argument("plan_critical_study: hold_time must be positive");
  if (!(in.force_max > 0)) throw std::invalid_argument("plan_critical_study: force_max must be positive");
  if (in.seeds < 1) throw std::invalid_argument("plan_critical_study: seeds must be 1 or more");

  const Planner p(in);
  CriticalPlan plan;
  const double H = p.hold();
  const HeldForces forces = held_forces_at(in.held, H, in.arrest_window);
  plan.estimate = held_estimate(in.held, forces, H, in.arrest_window);

  int in_flight = in.ramp && !in.ramp->finished ? 1 : 0;
  for (const auto& r : in.held) in_flight += !r.finished;
  if (in_flight > 0) {
    plan.reason = "waiting for the " + std::to_string(in_flight) + " runs in flight";
    return plan;
  }
  const auto stop = [&](CriticalVerdict v, std::string why) {
    plan.verdict = v;
    plan.reason = std::move(why);
    return plan;
  };
  if (!(in.budget_left > 0))
    return stop(CriticalVerdict::BudgetSpent, "the CPU budget is spent");
  for (const auto& r : in.held)
    if (!r.ok) return stop(CriticalVerdict::OutOfReach, "held run " + r.id + " (" + force_text(r.force) + ", seed " +
                                                             std::to_string(r.seed) + ") failed: " + r.error);

  // The batch, priced against the budget left.
  const auto submit = [&](std::vector<CriticalAction> actions, std::string why) {
    double cpu = 0;
    for (const auto& a : actions) cpu += a.expected_cpu;
    if (cpu > in.budget_left)
      return stop(CriticalVerdict::BudgetSpent, "the next " + std::to_string(actions.size()) + " runs (about " +
                                                    number(cpu) + " CPU s: " + why + ") exceed the budget left (" +
                                                    number(in.budget_left) + " CPU s)");
    plan.actions = std::move(actions);
    plan.reason = std::move(why);
    return plan;
  };

  // Range: the ramp's arrest force sets the starting bracket.
  if (!in.ramp) {
    return submit({range_ramp_action(in.force_max, in.first_seed, in.ramp_cpu)}, "the range ramp");
  }
  const CriticalRamp& ramp = *in.ramp;
  if (!ramp.ok) return stop(CriticalVerdict::OutOfReach, "the range ramp failed: " + ramp.error);
  if (!ramp.arrested)
    return stop(CriticalVerdict::OutOfReach,
                "the range ramp still flowed at its end (force 0): a longer design.ramp_time lets it arrest");
  if (!(ramp.arrest_time > 0))
    return stop(CriticalVerdict::OutOfReach, "the range ramp never flowed: F_c is above its force_start " +
                                                 number(in.force_max) + " (design.ramp_force_start)");
  if (!(ramp.arrest_force > 0))
    return stop(CriticalVerdict::OutOfReach,
                "the range ramp arrested only at force 0: F_c is not resolved by this ramp");

  if (in.held.empty()) {
    const double lo = ramp.arrest_force, hi = std::min(kCriticalUpperFactor * lo, in.force_max);
    std::vector<CriticalAction> first = {
        p.new_hold(lo, in.first_seed, H, "the ramp arrested at " + force_text(lo) + ": the bracket's lower end")};
    if (hi > lo)
      first.push_back(p.new_hold(hi, in.first_seed, H, "the bracket's upper end, " + number(kCriticalUpperFactor) +
                                                           " x the ramp's arrest force (at most force_start)"));
    return submit(first, "the starting bracket at hold " + number(H) + " tau");
  }

  const auto [lo, hi] = bracket_ends(forces);
  // Trajectories whose verdict at H is not known yet: extend them to H when they can change the bracket. Those
  // at forces inside it; with an open end, those at the nearest such force beyond the closed one.
  std::vector<double> unknown;
  for (const auto& [f, s] : forces) {
    if (s.known() || (lo && f <= *lo) || (hi && f >= *hi)) continue;
    if (lo && !hi && !unknown.empty()) break;  // the lowest above lo
    if (hi && !lo) unknown.clear();            // the highest below hi
    unknown.push_back(f);
  }
  std::vector<CriticalAction> extend;
  for (double f : unknown) {
    const HeldForce& s = forces.at(f);
    for (const auto& t : s.trajectories)
      if (hold_verdict(in.held, t.force, t.seed, H, in.arrest_window) == HoldVerdict::Unknown)
        extend.push_back(p.extension(t, H, force_text(f) + " seed " + std::to_string(t.seed) +
                                               " flowed at hold " + number(t.newest->hold) + " tau: extended to " +
                                               number(H) + " tau"));
  }
  if (!extend.empty()) return submit(extend, "verdicts at hold " + number(H) + " tau inside the bracket");

  if (!hi) {
    if (*lo >= in.force_max)
      return stop(CriticalVerdict::OutOfReach, "every held force up to force_start " + number(in.force_max) +
                                                   " arrests at hold " + number(H) + " tau");
    const double f = std::min(kCriticalExpandFactor * *lo, in.force_max);
    return submit({p.new_hold(f, in.first_seed, H, "no flowing force yet: " + force_text(f))},
                  "the bracket grows up");
  }
  if (!lo) {
    const double f = *hi / kCriticalExpandFactor;
    if (f < kCriticalForceFloor * in.force_max)
      return stop(CriticalVerdict::OutOfReach, "every held force down to " + number(*hi) + " flows at hold " +
                                                   number(H) + " tau");
    return submit({p.new_hold(f, in.first_seed, H, "no arrested force yet: " + force_text(f))},
                  "the bracket grows down");
  }

  const CriticalEstimate& e = plan.estimate;
  if (e.rel_width > in.target_rel_width) {
    const double mid = (*lo + *hi) / 2;
    return submit({p.new_hold(mid, in.first_seed, H, "bisection of [" + number(*lo) + ", " + number(*hi) + "]")},
                  "relative width " + number(e.rel_width) + " > target " + number(in.target_rel_width));
  }

  // Seeds at the bracket's ends.
  std::vector<CriticalAction> seeds;
  for (double f : {*lo, *hi}) {
    const HeldForce& s = forces.at(f);
    std::uint64_t seed = p.next_seed(s);
    for (int k = int(s.trajectories.size()); k < in.seeds; ++k, ++seed)
      seeds.push_back(p.new_hold(f, seed, H, "seed " + std::to_string(seed) + " at the bracket's end " + force_text(f)));
  }
  if (!seeds.empty()) return submit(seeds, std::to_string(in.seeds) + " seeds at each end of the bracket");

  // The hold: converged when no verdict at the bracket's ends changed from hold H/2 to H.
  std::string changed;
  if (H >= 2 * in.hold_time * (1 - 1e-9)) {
    for (double f : {*lo, *hi})
      for (const auto& t : forces.at(f).trajectories)
        if (hold_verdict(in.held, f, t.seed, H / 2, in.arrest_window) !=
            hold_verdict(in.held, f, t.seed, H, in.arrest_window))
          changed += (changed.empty() ? "" : ", ") + force_text(f) + " seed " + std::to_string(t.seed);
    if (changed.empty())
      return stop(CriticalVerdict::Met,
                  "relative width " + number(e.rel_width) + " <= target " + number(in.target_rel_width) +
                      ", and no verdict at the bracket's ends changed from hold " + number(H / 2) + " to " +
                      number(H) + " tau");
  }
  const double next = 2 * H;
  if (next > in.hold_max)
    return stop(CriticalVerdict::OutOfReach, "the hold would double to " + number(next) +
                                                 " tau, beyond the longest run allowed (" + number(in.hold_max) + " tau)");
  std::vector<CriticalAction> doubled;
  for (double f : {*lo, *hi})
    for (const auto& t : forces.at(f).trajectories)
      if (hold_verdict(in.held, f, t.seed, H, in.arrest_window) == HoldVerdict::Flowing)
        doubled.push_back(p.extension(t, next, force_text(f) + " seed " + std::to_string(t.seed) + " flows at hold " +
                                                   number(H) + " tau: extended to " + number(next) + " tau"));
  const std::string why = changed.empty() ? "the hold is doubled to check the verdicts at the bracket's ends"
                                          : "verdicts changed from hold " + number(H / 2) + " to " + number(H) +
                                                " tau (" + changed + "): the hold is doubled";
  if (doubled.empty()) return stop(CriticalVerdict::OutOfReach, "no trajectory at the bracket's ends flows to extend");
  return submit(doubled, why);
}

}  // namespace wetgran::analysis
