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

namespace {

void check_input(const CriticalPlanInput& in) {
  if (!(in.target_rel_width > 0) || !std::isfinite(in.target_rel_width))
    throw std::invalid_argument("plan_critical_study: the target width must be a positive number");
  if (!(in.hold_time > 0)) throw std::invalid_argument("plan_critical_study: hold_time must be positive");
  if (!(in.force_max > 0)) throw std::invalid_argument("plan_critical_study: force_max must be positive");
  if (in.seeds < 1) throw std::invalid_argument("plan_critical_study: seeds must be 1 or more");
}

int runs_in_flight(const CriticalPlanInput& in) {
  int in_flight = in.ramp && !in.ramp->finished ? 1 : 0;
  for (const auto& r : in.held) in_flight += !r.finished;
  return in_flight;
}

// How a pass ends: a verdict that stops the study, or a batch of runs priced against the budget left.
class PlanEnd {
 public:
  PlanEnd(CriticalPlan& plan, double budget_left) : plan_(plan), budget_left_(budget_left) {}

  CriticalPlan stop(CriticalVerdict v, std::string why) {
    plan_.verdict = v;
    plan_.reason = std::move(why);
    return plan_;
  }

  CriticalPlan submit(std::vector<CriticalAction> actions, std::string why) {
    double cpu = 0;
    for (const auto& a : actions) cpu += a.expected_cpu;
    if (cpu > budget_left_)
      return stop(CriticalVerdict::BudgetSpent, "the next " + std::to_string(actions.size()) + " runs (about " +
                                                    number(cpu) + " CPU s: " + why + ") exceed the budget left (" +
                                                    number(budget_left_) + " CPU s)");
    plan_.actions = std::move(actions);
    plan_.reason = std::move(why);
    return plan_;
  }

 private:
  CriticalPlan& plan_;
  double budget_left_;
};

// Why the finished range ramp sets no starting bracket (the study is out of reach); nullopt when it does.
std::optional<std::string> ramp_refusal(const CriticalRamp& ramp, double force_max) {
  if (!ramp.ok) return "the range ramp failed: " + ramp.error;
  if (!ramp.arrested)
    return "the range ramp still flowed at its end (force 0): a longer design.ramp_time lets it arrest";
  if (!(ramp.arrest_time > 0))
    return "the range ramp never flowed: F_c is above its force_start " + number(force_max) +
           " (design.ramp_force_start)";
  if (!(ramp.arrest_force > 0)) return "the range ramp arrested only at force 0: F_c is not resolved by this ramp";
  return std::nullopt;
}

// The first held runs: at the ramp's arrest force and, when below force_start, kCriticalUpperFactor above it.
CriticalPlan starting_bracket(const Planner& p, const CriticalPlanInput& in, double H, PlanEnd& end) {
  const double lo = in.ramp->arrest_force, hi = std::min(kCriticalUpperFactor * lo, in.force_max);
  std::vector<CriticalAction> first = {
      p.new_hold(lo, in.first_seed, H, "the ramp arrested at " + force_text(lo) + ": the bracket's lower end")};
  if (hi > lo)
    first.push_back(p.new_hold(hi, in.first_seed, H, "the bracket's upper end, " + number(kCriticalUpperFactor) +
                                                         " x the ramp's arrest force (at most force_start)"));
  return end.submit(first, "the starting bracket at hold " + number(H) + " tau");
}

// Trajectories whose verdict at H is not known yet: extend them to H when they can change the bracket. Those
// at forces inside it; with an open end, those at the nearest such force beyond the closed one.
std::vector<CriticalAction> extensions_to_hold(const Planner& p, const CriticalPlanInput& in,
                                               const HeldForces& forces, const BracketEnds& ends, double H) {
  const std::optional<double>& lo = ends.lo;
  const std::optional<double>& hi = ends.hi;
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
  return extend;
}

// A bracket with an open end grows by kCriticalExpandFactor towards it, within force_start and the force floor.
CriticalPlan grown_bracket(const Planner& p, const CriticalPlanInput& in, const BracketEnds& ends, double H,
                           PlanEnd& end) {
  if (!ends.hi) {
    const double lo = *ends.lo;
    if (lo >= in.force_max)
      return end.stop(CriticalVerdict::OutOfReach, "every held force up to force_start " + number(in.force_max) +
                                                       " arrests at hold " + number(H) + " tau");
    const double f = std::min(kCriticalExpandFactor * lo, in.force_max);
    return end.submit({p.new_hold(f, in.first_seed, H, "no flowing force yet: " + force_text(f))},
                      "the bracket grows up");
  }
  const double hi = *ends.hi;
  const double f = hi / kCriticalExpandFactor;
  if (f < kCriticalForceFloor * in.force_max)
    return end.stop(CriticalVerdict::OutOfReach, "every held force down to " + number(hi) + " flows at hold " +
                                                     number(H) + " tau");
  return end.submit({p.new_hold(f, in.first_seed, H, "no arrested force yet: " + force_text(f))},
                    "the bracket grows down");
}

// Seeds at the bracket's ends, up to in.seeds trajectories at each.
std::vector<CriticalAction> seeds_at_ends(const Planner& p, const CriticalPlanInput& in, const HeldForces& forces,
                                          double lo, double hi, double H) {
  std::vector<CriticalAction> seeds;
  for (double f : {lo, hi}) {
    const HeldForce& s = forces.at(f);
    std::uint64_t seed = p.next_seed(s);
    for (int k = int(s.trajectories.size()); k < in.seeds; ++k, ++seed)
      seeds.push_back(p.new_hold(f, seed, H, "seed " + std::to_string(seed) + " at the bracket's end " + force_text(f)));
  }
  return seeds;
}

// The trajectories at the bracket's ends whose verdict changed from hold H/2 to H, as a list for the reason.
std::string verdicts_changed(const CriticalPlanInput& in, const HeldForces& forces, double lo, double hi, double H) {
  std::string changed;
  for (double f : {lo, hi})
    for (const auto& t : forces.at(f).trajectories)
      if (hold_verdict(in.held, f, t.seed, H / 2, in.arrest_window) !=
          hold_verdict(in.held, f, t.seed, H, in.arrest_window))
        changed += (changed.empty() ? "" : ", ") + force_text(f) + " seed " + std::to_string(t.seed);
  return changed;
}

// The hold: converged when no verdict at the bracket's ends changed from hold H/2 to H; otherwise the ends'
// flowing trajectories are extended to 2 H.
CriticalPlan checked_hold(const Planner& p, const CriticalPlanInput& in, const HeldForces& forces, double lo,
                          double hi, double H, double rel_width, PlanEnd& end) {
  std::string changed;
  if (H >= 2 * in.hold_time * (1 - 1e-9)) {
    changed = verdicts_changed(in, forces, lo, hi, H);
    if (changed.empty())
      return end.stop(CriticalVerdict::Met,
                      "relative width " + number(rel_width) + " <= target " + number(in.target_rel_width) +
                          ", and no verdict at the bracket's ends changed from hold " + number(H / 2) + " to " +
                          number(H) + " tau");
  }
  const double next = 2 * H;
  if (next > in.hold_max)
    return end.stop(CriticalVerdict::OutOfReach, "the hold would double to " + number(next) +
                                                     " tau, beyond the longest run allowed (" + number(in.hold_max) +
                                                     " tau)");
  std::vector<CriticalAction> doubled;
  for (double f : {lo, hi})
    for (const auto& t : forces.at(f).trajectories)
      if (hold_verdict(in.held, f, t.seed, H, in.arrest_window) == HoldVerdict::Flowing)
        doubled.push_back(p.extension(t, next, force_text(f) + " seed " + std::to_string(t.seed) + " flows at hold " +
                                                   number(H) + " tau: extended to " + number(next) + " tau"));
  const std::string why = changed.empty() ? "the hold is doubled to check the verdicts at the bracket's ends"
                                          : "verdicts changed from hold " + number(H / 2) + " to " + number(H) +
                                                " tau (" + changed + "): the hold is doubled";
  if (doubled.empty())
    return end.stop(CriticalVerdict::OutOfReach, "no trajectory at the bracket's ends flows to extend");
  return end.submit(doubled, why);
}

}  // namespace

CriticalPlan plan_critical_study(const CriticalPlanInput& in) {
  check_input(in);
  const Planner p(in);
  CriticalPlan plan;
  const double H = p.hold();
  const HeldForces forces = held_forces_at(in.held, H, in.arrest_window);
  plan.estimate = held_estimate(in.held, forces, H, in.arrest_window);

  if (const int in_flight = runs_in_flight(in); in_flight > 0) {
    plan.reason = "waiting for the " + std::to_string(in_flight) + " runs in flight";
    return plan;
  }
  PlanEnd end(plan, in.budget_left);
  if (!(in.budget_left > 0)) return end.stop(CriticalVerdict::BudgetSpent, "the CPU budget is spent");
  for (const auto& r : in.held)
    if (!r.ok)
      return end.stop(CriticalVerdict::OutOfReach, "held run " + r.id + " (" + force_text(r.force) + ", seed " +
                                                       std::to_string(r.seed) + ") failed: " + r.error);

  // Range: the ramp's arrest force sets the starting bracket.
  if (!in.ramp) return end.submit({range_ramp_action(in.force_max, in.first_seed, in.ramp_cpu)}, "the range ramp");
  if (auto refused = ramp_refusal(*in.ramp, in.force_max)) return end.stop(CriticalVerdict::OutOfReach, *refused);
  if (in.held.empty()) return starting_bracket(p, in, H, end);

  const BracketEnds ends = bracket_ends(forces);
  const std::vector<CriticalAction> extend = extensions_to_hold(p, in, forces, ends, H);
  if (!extend.empty()) return end.submit(extend, "verdicts at hold " + number(H) + " tau inside the bracket");
  if (!ends.lo || !ends.hi) return grown_bracket(p, in, ends, H, end);

  const double lo = *ends.lo, hi = *ends.hi;
  const double rel_width = plan.estimate.rel_width;
  if (rel_width > in.target_rel_width)
    return end.submit({p.new_hold((lo + hi) / 2, in.first_seed, H,
                                  "bisection of [" + number(lo) + ", " + number(hi) + "]")},
                      "relative width " + number(rel_width) + " > target " + number(in.target_rel_width));
  const std::vector<CriticalAction> seeds = seeds_at_ends(p, in, forces, lo, hi, H);
  if (!seeds.empty()) return end.submit(seeds, std::to_string(in.seeds) + " seeds at each end of the bracket");
  return checked_hold(p, in, forces, lo, hi, H, rel_width, end);
}

}  // namespace wetgran::analysis
