#include "wetgran/run/run_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/neighbor_list.h"
#include "engine/packing.h"
#include "engine/run_length.h"
#include "engine/time_step.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/units.h"

namespace wetgran {
namespace {

// Relative slack for comparisons of derived quantities that are computed two ways (e.g. dt_factor x auto dt
// against collision time / steps): a bound that holds exactly must not fail by round-off.
constexpr double kSlack = 1e-12;

std::string num(double v) { return format_number(v, 3); }

// Bounds in messages are rounded inwards to 3 significant digits, so that a value copied from one is
// accepted (the checks allow kSlack, more than the 1e-11 units of 3 digits nudged here).
double round_down(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return std::floor(v / unit + 1e-11) * unit;
}
double round_up(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return std::ceil(v / unit - 1e-11) * unit;
}

// The boundary of {C in the field's range : ok(C)} by bisection in log C, for ok monotone in C:
// with ok_above, the smallest such C (returns more than the range's top when there is none), else the
// largest (returns 0 when there is none).
template <class Ok>
double c_boundary(Ok ok, bool ok_above) {
  const double top = run_parameter("C").range.hi, bottom = 5e-324;
  if (ok_above && !ok(top)) return 2 * top;
  if (!ok_above && !ok(bottom)) return 0;
  double lo = std::log(bottom), hi = std::log(top);
  for (int k = 0; k < 200 && hi - lo > 1e-9; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ok(std::exp(mid)) == ok_above ? hi : lo) = mid;
  }
  return std::exp(ok_above ? hi : lo);
}

// The static overlap of two small disks held by a bridge: (F_c / k)^(1/alpha). Only with bridges (eps > 0).
void check_capillary_overlap(const RunSpec& s) {
  if (!(s.eps > 0)) return;
  const double delta_s = engine::static_capillary_overlap(s.C, s.alpha);
  const double limit = s.max_overlap * units::kRadiusSmall;
  if (delta_s <= limit) return;
  // delta_s <= limit  <=>  k >= F_c / limit^alpha, k = C sqrt(R_s / 2).
  const double c_min = units::kCapillaryForce / std::pow(limit, s.alpha) / engine::small_pair_stiffness(1.0);
  const std::string what = "the capillary force alone presses two small disks to an overlap of " + num(delta_s) +
                           " D ((F_c / (C sqrt(R_s/2)))^(1/alpha) with alpha " + num(s.alpha) +
                           "), beyond max_overlap x R_s = " + num(limit) + " D, so every bridged contact fails";
  if (c_min <= run_parameter("C").range.hi) {
    throw ValidationError("C", "value " + num(s.C) + " is too soft: " + what,
                          FieldRange{round_up(c_min), run_parameter("C").range.hi}.text() + " at this alpha and max_overlap");
  }
  throw ValidationError("max_overlap", "value " + num(s.max_overlap) + " is too small for C " + num(s.C) + ": " + what,
                        FieldRange{round_up(delta_s / units::kRadiusSmall), run_parameter("max_overlap").range.hi}.text() +
                            " at this C and alpha");
}

// The time step used is finite, positive, at most kMaxTimeStep and resolves collisions.
void check_time_step(const RunSpec& s) {
  const bool explicit_dt = s.dt > 0;
  const double t_coll = engine::collision_time(s.C, s.alpha, s.shear_rate);
  const double auto_dt = engine::auto_time_step(s.C, s.alpha, s.shear_rate);
  if (!explicit_dt) {
    auto auto_ok = [&](double c) {
      const double a = engine::auto_time_step(c, s.alpha, s.shear_rate);
      return std::isfinite(a) && a > 0 && a <= kMaxTimeStep;
    };
    if (!auto_ok(s.C)) {
      const double c_min = c_boundary(auto_ok, true);
      throw ValidationError("C", "value " + num(s.C) + " with alpha " + num(s.alpha) +
                                     " is too soft: the automatic time step (collision time / " +
                                     num(engine::kStepsPerCollision) + ") is " + num(auto_dt) + " tau, not in " +
                                     FieldRange{0, kMaxTimeStep, true}.text() + " tau",
                            FieldRange{round_up(c_min), run_parameter("C").range.hi}.text() + " at this alpha");
    }
    if (auto_dt * s.dt_factor > kMaxTimeStep * (1 + kSlack)) {
      throw ValidationError("dt_factor", "value " + num(s.dt_factor) + " gives dt = " + num(auto_dt * s.dt_factor) +
                                             " tau, more than " + num(kMaxTimeStep) + " tau",
                            FieldRange{0, round_down(kMaxTimeStep / auto_dt), true}.text());
    }
  }
  const double dt = resolved_time_step(s);
  const double n_min = kMinStepsPerCollision;
  if (t_coll / dt * (1 + kSlack) >= n_min) return;
  const std::string why = " steps per collision time (" + num(t_coll) + " tau at C " + num(s.C) + ", alpha " +
                          num(s.alpha) + ", shear_rate " + num(s.shear_rate) + "); with fewer than " + num(n_min) +
                          " no integrator resolves a collision";
  if (explicit_dt) {
    throw ValidationError("dt", "value " + num(s.dt) + " tau is " + num(t_coll / dt) + why,
                          FieldRange{0, round_down(t_coll / n_min), true}.text() + " at these C, alpha, shear_rate");
  }
  throw ValidationError("dt_factor", "value " + num(s.dt_factor) + " gives dt = " + num(dt) + " tau, " +
                                         num(t_coll / dt) + why,
                        FieldRange{0, round_down(engine::kStepsPerCollision / n_min), true}.text());
}

// The step count, finite and at most kMaxSteps. The field named is the one furthest from its default in
// the direction of more steps, among those that alone can bring the count into range.
void check_step_count(const RunSpec& s) {
  const double dt = resolved_time_step(s);
  const double steps = engine::step_count(s.strain, s.shear_rate, dt);
  if (steps <= kMaxSteps) return;
  const RunSpec d;  // the defaults: what "furthest from typical" is measured against
  const double t_total = s.strain * engine::time_per_strain(s.shear_rate);
  const double dt_ref = engine::auto_time_step(d.C, d.alpha, s.shear_rate);  // the default's dt
  const double dt_max = std::min(kMaxTimeStep, engine::collision_time(s.C, s.alpha, s.shear_rate) /
                                                   kMinStepsPerCollision);
  struct Candidate {
    const char* field;
    double excess;  // how many times further than the default it is, towards more steps
    bool can_fix;
    std::string allowed;
  };
  std::vector<Candidate> cands;
  {
    const double top = kMaxSteps * dt / engine::time_per_strain(s.shear_rate);
    // A cosine or stress run's length is its parameter time (run_spec.h).
    const bool timed = timed_protocol(s.protocol);
    const double typical = timed ? run_parameter("time").default_value.get<double>() : d.strain;
    cands.push_back({run_length_name(s.protocol), s.strain / typical, top > 0, FieldRange{0, round_down(top), true}.text()});
  }
  if (s.shear_rate > 0) {
    // The automatic dt shrinks a little as the shear rate grows (impact speed 1 + 2 shear_rate): iterate.
    double g = s.strain / (kMaxSteps * dt);
    for (int k = 0; k < 4 && std::isfinite(g); ++k) {
      RunSpec t = s;
      t.shear_rate = std::min(g, run_parameter("shear_rate").range.hi);
      g = s.strain / (kMaxSteps * resolved_time_step(t));
    }
    cands.push_back({"shear_rate", d.shear_rate / s.shear_rate, g <= run_parameter("shear_rate").range.hi,
                     FieldRange{round_up(g), run_parameter("shear_rate").range.hi}.text()});
  }
  if (s.dt > 0) {
    const double lo = t_total / kMaxSteps;
    cands.push_back({"dt", dt_ref / dt, lo <= dt_max, FieldRange{round_up(lo), round_down(dt_max)}.text()});
  } else {
    const double auto_dt = engine::auto_time_step(s.C, s.alpha, s.shear_rate);
    const double lo = t_total / (kMaxSteps * auto_dt);
    const double hi = std::min(run_parameter("dt_factor").range.hi, dt_max / auto_dt);
    cands.push_back({"dt_factor", 1.0 / s.dt_factor, lo <= hi, FieldRange{round_up(lo), round_down(hi)}.text()});
    // Hard disks (or a small alpha) make the automatic dt small.
    auto few_enough = [&](double c) {
      const double a = engine::auto_time_step(c, s.alpha, s.shear_rate) * s.dt_factor;
      return engine::step_count(s.strain, s.shear_rate, a) <= kMaxSteps;
    };
    const double c_max = c_boundary(few_enough, false);
    cands.push_back({"C", dt_ref / auto_dt, c_max > 0,
                     FieldRange{0, round_down(c_max), true}.text()});
  }
  const Candidate* pick = nullptr;
  for (const auto& c : cands) {
    const bool better = !pick || (c.can_fix && !pick->can_fix) ||
                        (c.can_fix == pick->can_fix && c.excess > pick->excess);
    if (better) pick = &c;
  }
  const std::string formula = s.shear_rate > 0 ? "strain / (shear_rate dt) = " + num(s.strain) + " / (" +
                                                     num(s.shear_rate) + " x " + num(dt) + ")"
                               : timed_protocol(s.protocol) ? "time / dt = " + num(s.strain) + " / " + num(dt)
                                                                : "strain / dt (unsheared: strain is a time) = " +
                                                                      num(s.strain) + " / " + num(dt);
  throw ValidationError(pick->field,
                        "the run would take " + num(steps) + " steps (" + formula +
                            "), more than the engine's limit of " + num(kMaxSteps),
                        pick->allowed + " at the other fields' values");
}

// A thread works on whole list blocks (NeighborList::kBlock disks), so a run has at most one per block.
void check_threads(const RunSpec& s) {
  const int disks = engine::disk_count(s.phi, s.L);
  const int blocks = std::max(1, (disks + engine::NeighborList::kBlock - 1) / engine::NeighborList::kBlock);
  if (s.threads <= blocks) return;
  throw ValidationError("threads",
                        "value " + std::to_string(s.threads) + " is more than one thread per block of " +
                            std::to_string(engine::NeighborList::kBlock) + " disks: this box holds " +
                            std::to_string(disks) + " disks (phi " + num(s.phi) + ", L " + num(s.L) + "), " +
                            std::to_string(blocks) + (blocks == 1 ? " block" : " blocks"),
                        "[1, " + std::to_string(blocks) + "] at this phi and L (or a larger L)");
}

// Fine stripes are at least 1 D wide, so that each holds disks at any packing fraction the table allows.
void check_fine_stripes(const RunSpec& s) {
  if (s.fine_stripes <= s.L) return;
  throw ValidationError("fine_stripes",
                        "value " + std::to_string(s.fine_stripes) + " makes stripes narrower than 1 D in a box of L " +
                            num(s.L),
                        "integer [0, " + std::to_string(static_cast<int>(std::floor(s.L))) + "] at this L");
}

}  // namespace

void validate_derived(const RunSpec& s) {
  check_threads(s);
  check_fine_stripes(s);
  check_capillary_overlap(s);
  check_time_step(s);
  check_step_count(s);
}

}  // namespace wetgran
