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

const char* to_string(CriticalActionKind k) {
  switch (k) {
    case CriticalActionKind::Ramp: return "ramp";
    case CriticalActionKind::Hold: return "hold";
    case CriticalActionKind::Extend: return "extend";
  }
  return "hold";
}

nlohmann::json to_json(const CriticalEstimate& e) {
  using json_out::num;
  if (!e.defined) return {{"defined", false}, {"note", e.note}, {"hold", num(e.hold)}};
  return {{"defined", true},          {"lo", num(e.lo)},
          {"hi", num(e.hi)},          {"rel_width", num(e.rel_width)},
          {"F_c", num(e.F_c)},        {"F_c_err", num(e.F_c_err)},
          {"half_width", num(e.half_width)}, {"seed_scatter", num(e.seed_scatter)},
          {"seeds_used", e.seeds_used}, {"hold", num(e.hold)}};
}

nlohmann::json to_json(const CriticalAction& a) {
  using json_out::num;
  nlohmann::json j = {{"action", to_string(a.kind)}, {"seed", a.seed}, {"expected_cpu", num(a.expected_cpu)},
                      {"reason", a.reason}};
  if (a.kind != CriticalActionKind::Ramp) {
    j["force"] = num(a.force);
    j["hold"] = num(a.hold);
  }
  if (a.kind == CriticalActionKind::Extend) j["parent"] = a.parent;
  return j;
}

namespace {

// Two holds are the same when they agree to 1e-9 of the longer (holds are T times powers of 2).
bool same_hold(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

bool verdict_of(const CriticalHeldRun& r) { return r.arrested; }

}  // namespace

HoldVerdict hold_verdict(const std::vector<CriticalHeldRun>& held, double force, std::uint64_t seed, double h,
                         double arrest_window) {
  const CriticalHeldRun* exact = nullptr;
  const CriticalHeldRun* longer = nullptr;   // the longest finished run beyond h
  const CriticalHeldRun* shorter = nullptr;  // the longest finished run short of h
  for (const auto& r : held) {
    if (r.force != force || r.seed != seed || !r.finished || !r.ok) continue;
    if (same_hold(r.hold, h)) exact = &r;
    else if (r.hold > h) { if (!longer || r.hold > longer->hold) longer = &r; }
    else if (!shorter || r.hold > shorter->hold) shorter = &r;
  }
  if (exact) return verdict_of(*exact) ? HoldVerdict::Arrested : HoldVerdict::Flowing;
  if (longer)
    return longer->arrested && longer->arrest_time + arrest_window <= h * (1 + 1e-9) ? HoldVerdict::Arrested
                                                                                      : HoldVerdict::Flowing;
  if (shorter && shorter->arrested) return HoldVerdict::Arrested;
  return HoldVerdict::Unknown;
}

namespace {

struct Trajectory {
  double force = 0;
  std::uint64_t seed = 0;
  const CriticalHeldRun* newest = nullptr;  // its finished run of the longest hold
};

struct ForceState {
  std::vector<Trajectory> trajectories;
  int arrested = 0, flowing = 0, unknown = 0;
  bool known() const { return unknown == 0 && !trajectories.empty(); }
  bool arrested_majority() const { return 2 * arrested > arrested + flowing; }
};

class Planner {
 public:
  explicit Planner(const CriticalPlanInput& in) : in_(in) {
    for (const auto& r : in.held) {
      auto& t = trajectories_[{r.force, r.seed}];
      t.force = r.force;
      t.seed = r.seed;
      if (r.finished && (!t.newest || r.hold > t.newest->hold)) t.newest = &r;
      hold_ = std::max(hold_, r.hold);
    }
    if (in.held.empty()) hold_ = in.hold_time;
    double per_tau_sum = 0;
    int per_tau_runs = 0;
    for (const auto& [_, t] : trajectories_)
      if (t.newest && t.newest->ok) {
        per_tau_sum += t.newest->cpu_seconds / (in.hold_ramp_time + t.newest->hold);
        ++per_tau_runs;
      }
    cpu_per_tau_ = per_tau_runs > 0 ? per_tau_sum / per_tau_runs : in.cpu_per_tau;
  }

  double hold() const { return hold_; }

  // Every force's trajectories and their verdicts at hold h, by force.
  std::map<double, ForceState> forces_at(double h) const {
    std::map<double, ForceState> out;
    for (const auto& [key, t] : trajectories_) {
      auto& f = out[key.first];
      f.trajectories.push_back(t);
      switch (hold_verdict(in_.held, t.force, t.seed, h, in_.arrest_window)) {
        case HoldVerdict::Arrested: ++f.arrested; break;
        case HoldVerdict::Flowing: ++f.flowing; break;
        case HoldVerdict::Unknown: ++f.unknown; break;
      }
    }
    return out;
  }

  CriticalEstimate estimate(const std::map<double, ForceState>& forces, double h) const {
    CriticalEstimate e;
    e.hold = h;
    const auto [lo, hi] = bracket(forces);
    if (!lo || !hi) {
      e.note = !hi ? "no held force flows at hold " + number(h) + " tau yet"
                   : "no held force below " + number(*hi) + " arrests at hold " + number(h) + " tau yet";
      return e;
    }
    e.defined = true;
    e.lo = *lo;
    e.hi = *hi;
    e.F_c = (e.lo + e.hi) / 2;
    e.half_width = (e.hi - e.lo) / 2;
    e.rel_width = (e.hi - e.lo) / e.F_c;
    // Each seed's own bracket over the forces it ran at.
    std::set<std::uint64_t> seeds;
    for (const auto& [key, _] : trajectories_) seeds.insert(key.second);
    std::vector<double> mids;
    for (std::uint64_t s : seeds) {
      std::optional<double> s_lo, s_hi;
      std::vector<std::pair<double, HoldVerdict>> verdicts;
      for (const auto& [key, _] : trajectories_)
        if (key.second == s) verdicts.push_back({key.first, hold_verdict(in_.held, key.first, s, h, in_.arrest_window)});
      for (const auto& [f, v] : verdicts)
        if (v == HoldVerdict::Flowing && (!s_hi || f < *s_hi)) s_hi = f;
      for (const auto& [f, v] : verdicts)
        if (v == HoldVerdict::Arrested && (!s_hi || f < *s_hi) && (!s_lo || f > *s_lo)) s_lo = f;
      if (s_lo && s_hi) mids.push_back((*s_lo + *s_hi) / 2);
      else if (s_lo || s_hi) mids.push_back(s_lo ? *s_lo : *s_hi);  // a one-sided seed counts at its bound
    }
    e.seeds_used = int(mids.size());
    // The seeds' part: the Student-t standard error of their midpoints (aggregate.h), as the sustained
    // reading of GET /v1/critical-forces takes it, so that two or three seeds cannot claim a tiny error.
    double seed_err = 0.0;
    if (mids.size() >= 2) {
      const Estimate m = mean_with_t_stderr(mids);
      seed_err = m.err;
      e.seed_scatter = m.err * std::sqrt(double(mids.size())) / student_t_factor(int(mids.size()));
    }
    e.F_c_err = std::hypot(e.half_width, seed_err);
    return e;
  }

  // hi: the lowest known flowing force; lo: the highest known arrested force below hi.
  static std::pair<std::optional<double>, std::optional<double>> bracket(const std::map<double, ForceState>& forces) {
    std::optional<double> lo, hi;
    for (const auto& [f, s] : forces)
      if (s.known() && !s.arrested_majority()) {
        hi = f;
        break;
      }
    for (const auto& [f, s] : forces)
      if (s.known() && s.arrested_majority() && (!hi || f < *hi)) lo = f;
    return {lo, hi};
  }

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

  CriticalAction extension(const Trajectory& t, double h, std::string why) const {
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

  std::uint64_t next_seed(const ForceState& f) const {
    std::uint64_t next = in_.first_seed;
    for (const auto& t : f.trajectories) next = std::max(next, t.seed + 1);
    return next;
  }

 private:
  const CriticalPlanInput& in_;
  std::map<std::pair<double, std::uint64_t>, Trajectory> trajectories_;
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
  const auto forces = p.forces_at(H);
  plan.estimate = p.estimate(forces, H);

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

  const auto [lo, hi] = Planner::bracket(forces);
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
    const ForceState& s = forces.at(f);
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
    const ForceState& s = forces.at(f);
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
