#include "wetgran/analysis/held_bracket.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "analysis/text.h"
#include "wetgran/analysis/aggregate.h"

namespace wetgran::analysis {

using text::number;

namespace {

// Two holds are the same when they agree to 1e-9 of the longer (holds are T times powers of 2).
bool same_hold(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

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
  if (exact) return exact->arrested ? HoldVerdict::Arrested : HoldVerdict::Flowing;
  if (longer)
    return longer->arrested && longer->arrest_time + arrest_window <= h * (1 + 1e-9) ? HoldVerdict::Arrested
                                                                                      : HoldVerdict::Flowing;
  if (shorter && shorter->arrested) return HoldVerdict::Arrested;
  return HoldVerdict::Unknown;
}

HeldForces held_forces_at(const std::vector<CriticalHeldRun>& held, double h, double arrest_window) {
  std::map<std::pair<double, std::uint64_t>, HeldTrajectory> trajectories;
  for (const auto& r : held) {
    auto& t = trajectories[{r.force, r.seed}];
    t.force = r.force;
    t.seed = r.seed;
    if (r.finished && (!t.newest || r.hold > t.newest->hold)) t.newest = &r;
  }
  HeldForces out;
  for (const auto& [key, t] : trajectories) {
    auto& f = out[key.first];
    f.trajectories.push_back(t);
    switch (hold_verdict(held, t.force, t.seed, h, arrest_window)) {
      case HoldVerdict::Arrested: ++f.arrested; break;
      case HoldVerdict::Flowing: ++f.flowing; break;
      case HoldVerdict::Unknown: ++f.unknown; break;
    }
  }
  return out;
}

BracketEnds bracket_ends(const HeldForces& forces) {
  BracketEnds b;
  for (const auto& [f, s] : forces)
    if (s.known() && !s.arrested_majority()) {
      b.hi = f;
      break;
    }
  for (const auto& [f, s] : forces)
    if (s.known() && s.arrested_majority() && (!b.hi || f < *b.hi)) b.lo = f;
  return b;
}

CriticalEstimate held_estimate(const std::vector<CriticalHeldRun>& held, const HeldForces& forces, double h,
                               double arrest_window) {
  CriticalEstimate e;
  e.hold = h;
  const auto [lo, hi] = bracket_ends(forces);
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
  // Each seed's own value over the forces it ran at.
  std::set<std::uint64_t> seeds;
  for (const auto& [_, f] : forces)
    for (const auto& t : f.trajectories) seeds.insert(t.seed);
  std::vector<double> values;
  for (std::uint64_t s : seeds) {
    std::optional<double> s_lo, s_hi;
    std::vector<std::pair<double, HoldVerdict>> verdicts;
    for (const auto& [force, f] : forces)
      for (const auto& t : f.trajectories)
        if (t.seed == s) verdicts.push_back({force, hold_verdict(held, force, s, h, arrest_window)});
    for (const auto& [f, v] : verdicts)
      if (v == HoldVerdict::Flowing && (!s_hi || f < *s_hi)) s_hi = f;
    for (const auto& [f, v] : verdicts)
      if (v == HoldVerdict::Arrested && (!s_hi || f < *s_hi) && (!s_lo || f > *s_lo)) s_lo = f;
    if (s_lo && s_hi) values.push_back((*s_lo + *s_hi) / 2);
    else if (s_lo || s_hi) values.push_back(s_lo ? *s_lo : *s_hi);  // a one-sided seed counts at its bound
  }
  e.seeds_used = int(values.size());
  if (values.size() >= 2) {
    const Estimate m = mean_with_t_stderr(values);
    e.seed_err = m.err;
    e.seed_scatter = m.err * std::sqrt(double(values.size())) / student_t_factor(int(values.size()));
  }
  e.F_c_err = std::hypot(e.half_width, e.seed_err);
  return e;
}

}  // namespace wetgran::analysis
