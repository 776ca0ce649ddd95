#include "wetgran/analysis/stress_flow_curve.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "analysis/json_out.h"
#include "analysis/json_read.h"
#include "analysis/text.h"
#include "wetgran/analysis/fit.h"
#include "wetgran/analysis/held_bracket.h"
#include "wetgran/units.h"
#include "wetgran/validation_error.h"

namespace wetgran::analysis {

namespace jr = json_read;
using json_out::num;
using nlohmann::json;

bool is_stress_result(const json& result) {
  const json* params = result.is_object() && result.contains("params") ? &result["params"] : nullptr;
  return params && params->is_object() && params->contains("protocol") && (*params)["protocol"] == kStressProtocol;
}

StressDigest stress_digest_from_result(const json& result, const std::string& id) {
  if (!is_stress_result(result))
    throw ValidationError("params.protocol", "is not \"stress\": the stress flow curve reads stress runs only",
                          "\"stress\"");
  if (jr::string(result, "status", "") != "ok")
    throw ValidationError("status", "is not \"ok\": an unfinished run has no flow to read", "\"ok\"");
  const json& params = jr::object(result, "params", "");
  const json& summary = jr::object(result, "summary", "");
  StressDigest d;
  d.id = id;
  d.phi = jr::number(params, "phi", "params");
  d.eps = jr::number(params, "eps", "params");
  d.L = jr::number(params, "L", "params");
  d.seed = static_cast<std::uint64_t>(jr::number(params, "seed", "params"));
  d.stress = jr::number(params, "stress", "params");
  const json& start = jr::member(params, "stress_start", "params");
  const double ramp_time = jr::number(params, "ramp_time", "params");
  d.after_flow = start.is_number() && ramp_time > 0 && start.get<double>() > d.stress;
  d.held_from = start.is_number() && ramp_time > 0 ? ramp_time : 0;
  d.hold = jr::number(params, "time", "params") - d.held_from;
  d.arrest_window = jr::number(params, "arrest_window", "params");
  const json& arrest = jr::object(summary, "arrest", "summary");
  d.arrested = jr::boolean(arrest, "arrested", "summary.arrest");
  if (d.arrested) d.arrest_time = jr::number(arrest, "time", "summary.arrest");
  d.shear_rate_mean = jr::number(summary, "shear_rate_mean", "summary");
  return d;
}

namespace {

std::string stress_text(double stress) { return "stress " + text::number(stress); }

// Each trajectory (stress, seed) once: its finished run of the longest hold.
std::vector<const StressDigest*> newest_of(const std::vector<const StressDigest*>& runs) {
  std::map<std::pair<double, std::uint64_t>, const StressDigest*> newest;
  for (const StressDigest* d : runs) {
    const StressDigest*& n = newest[{d->stress, d->seed}];
    if (!n || d->hold > n->hold || (d->hold == n->hold && d->id < n->id)) n = d;
  }
  std::vector<const StressDigest*> out;
  for (const auto& [_, d] : newest) out.push_back(d);
  return out;
}

std::vector<StressLevel> levels_of(const std::vector<const StressDigest*>& runs) {
  std::map<double, std::vector<const StressDigest*>> by_stress;
  for (const StressDigest* d : newest_of(runs)) {
    auto it = std::find_if(by_stress.begin(), by_stress.end(), [&](const auto& e) { return same_value(e.first, d->stress); });
    (it == by_stress.end() ? by_stress[d->stress] : it->second).push_back(d);
  }
  std::vector<StressLevel> out;
  for (auto& [stress, group] : by_stress) {
    std::sort(group.begin(), group.end(), [](const auto* a, const auto* b) { return std::tie(a->seed, a->id) < std::tie(b->seed, b->id); });
    StressLevel level;
    level.stress = stress;
    std::vector<double> rates;
    for (const StressDigest* d : group) {
      if (d->arrested) {
        level.arrested.push_back({d->id, d->seed, *d->arrest_time});
      } else {
        rates.push_back(d->shear_rate_mean);
      }
    }
    level.flowing = static_cast<int>(rates.size());
    if (!rates.empty()) level.shear_rate = mean_with_t_stderr(rates);
    out.push_back(std::move(level));
  }
  return out;
}

const char* verdict_word(HoldVerdict v) {
  switch (v) {
    case HoldVerdict::Arrested: return "arrested";
    case HoldVerdict::Flowing: return "flowing";
    case HoldVerdict::Unknown: return "unknown";
  }
  return "unknown";
}

// One start's runs as held_bracket.h reads them (a stress as its force, the hold counted from the end of the
// ramp), with their longest hold and longest arrest window.
struct HeldStressRuns {
  std::vector<CriticalHeldRun> held;
  double hold = 0, window = 0;
};

HeldStressRuns held_runs_of(const std::vector<const StressDigest*>& runs) {
  HeldStressRuns out;
  for (const StressDigest* d : runs) {
    CriticalHeldRun h;
    h.id = d->id;
    h.force = d->stress;
    h.seed = d->seed;
    h.hold = d->hold;
    h.finished = h.ok = true;
    h.arrested = d->arrested;
    if (d->arrested) h.arrest_time = std::max(0.0, *d->arrest_time - d->held_from);
    out.held.push_back(h);
    out.hold = std::max(out.hold, d->hold);
    out.window = std::max(out.window, d->arrest_window);
  }
  return out;
}

// Each trajectory's verdict at the longest hold into `b`; a verdict still unknown and a level whose seeds
// disagree are said in `warnings`.
void read_verdicts(const HeldStressRuns& r, const HeldForces& levels, const std::string& name, StressBracket& b,
                   std::vector<std::string>& warnings) {
  const double H = r.hold;
  for (const auto& [stress, level] : levels) {
    for (const HeldTrajectory& t : level.trajectories) {
      const HoldVerdict v = hold_verdict(r.held, stress, t.seed, H, r.window);
      b.trajectories.push_back({stress, t.seed, t.newest->id, t.newest->hold, verdict_word(v)});
      if (v == HoldVerdict::Unknown)
        warnings.push_back(name + ": " + stress_text(stress) + " seed " + std::to_string(t.seed) + " flowed to hold " +
                           text::number(t.newest->hold) + " tau only: its verdict at hold " + text::number(H) +
                           " tau is unknown until it is extended");
    }
    if (level.arrested > 0 && level.flowing > 0)
      warnings.push_back(name + ": " + stress_text(stress) + ": " + std::to_string(level.arrested) + " of " +
                         std::to_string(level.arrested + level.flowing) + " seeds arrested at hold " +
                         text::number(H) + " tau; the majority's verdict is the level's");
  }
}

// A closed bracket has converged when no verdict at its ends changed from hold H/2 to H.
void check_convergence(const HeldStressRuns& r, const HeldForces& levels, const std::string& name, StressBracket& b,
                       std::vector<std::string>& warnings) {
  const double H = r.hold;
  for (double end : {*b.below, *b.above})
    for (const HeldTrajectory& t : levels.at(end).trajectories)
      if (hold_verdict(r.held, end, t.seed, H / 2, r.window) != hold_verdict(r.held, end, t.seed, H, r.window))
        b.changed.push_back(stress_text(end) + " seed " + std::to_string(t.seed));
  b.converged = b.changed.empty();
  if (!b.converged) {
    std::string list;
    for (const auto& c : b.changed) list += (list.empty() ? "" : ", ") + c;
    warnings.push_back(name + " has not converged: verdicts changed from hold " + text::number(H / 2) + " to " +
                       text::number(H) + " tau (" + list + "); the ends' flowing trajectories extended to " +
                       text::number(2 * H) + " tau decide");
  }
}

// The threshold of one start's runs by held_bracket.h's rule at their longest hold; what it cannot settle is
// said in `warnings`, each sentence naming the threshold `name`.
StressBracket threshold_of(const std::vector<const StressDigest*>& runs, const std::string& name,
                           std::vector<std::string>& warnings) {
  StressBracket b;
  if (runs.empty()) {
    warnings.push_back(name + " is not bracketed: no held stress of its start was run");
    return b;
  }
  const HeldStressRuns r = held_runs_of(runs);
  const double H = r.hold, window = r.window;
  for (const StressDigest* d : runs)
    if (d->arrest_window != window) {
      warnings.push_back(name + ": the runs' arrest windows differ; the verdicts are read with the longest, " +
                         text::number(window) + " tau");
      break;
    }
  b.hold = H;
  const HeldForces levels = held_forces_at(r.held, H, window);
  const CriticalEstimate e = held_estimate(r.held, levels, H, window);
  const BracketEnds ends = bracket_ends(levels);
  b.below = ends.lo;
  b.above = ends.hi;
  if (e.defined) {
    b.value = e.F_c;
    b.err = e.F_c_err;
  }
  read_verdicts(r, levels, name, b, warnings);
  if (!b.closed()) {
    warnings.push_back(name + " is not bracketed at hold " + text::number(H) + " tau: " + e.note);
    return b;
  }
  check_convergence(r, levels, name, b, warnings);
  return b;
}

}  // namespace

StressFlowCurve stress_flow_curve(const PointKey& key, const std::vector<StressDigest>& runs) {
  StressFlowCurve c;
  c.key = key;
  std::vector<const StressDigest*> rest, flow;
  for (const StressDigest& d : runs)
    if (key.matches(d)) (d.after_flow ? flow : rest).push_back(&d);
  c.from_rest = levels_of(rest);
  c.after_flow = levels_of(flow);
  c.yield = threshold_of(rest, "sigma_y", c.warnings);
  c.arrest = threshold_of(flow, "sigma_a_stress", c.warnings);
  if (c.yield.closed() && c.arrest.closed()) c.ratio = *c.yield.value / *c.arrest.value;
  return c;
}

void add_shear_fit(StressFlowCurve& c, const std::vector<RunDigest>& shear, const FitOptions& opt) {
  if (shear.empty()) return;
  try {
    c.shear_fit = to_json(fit_point(shear, opt));
  } catch (const std::invalid_argument& e) {
    c.warnings.push_back(std::string("the shear runs of the point give no fit: ") + e.what());
  }
}

namespace {

using document::field;
using document::Null;

// A number of the point key, written as the document's top-level phi, eps or L.
document::Field<StressFlowCurve> key_field(const std::string& name, double PointKey::*member, const std::string& unit,
                                           const std::string& meaning) {
  auto f = document::custom<StressFlowCurve>(
      name, meaning, [] { return json{{"type", "number"}}; },
      [member](const StressFlowCurve& c) { return num(c.key.*member); },
      [member, name](StressFlowCurve& c, const json& j, const std::string& path) {
        c.key.*member = document::detail::number(j, name, path, Null::Never);
      });
  f.unit = unit;
  return f;
}

}  // namespace

const document::Table<StressLevel::Arrested>& document_table(document::Tag<StressLevel::Arrested>) {
  using A = StressLevel::Arrested;
  static const document::Table<A> t{"",
                                    "an arrested run of the level (rate 0)",
                                    {field("id", &A::id, "", "the run (a file name offline, a run id in the daemon)"),
                                     field("seed", &A::seed, "", "its seed"),
                                     field("time", &A::time, units::kTimeUnit, "its arrest time t_a")}};
  return t;
}

const document::Table<StressLevel>& document_table(document::Tag<StressLevel>) {
  using S = StressLevel;
  // flowing is read before shear_rate: the estimate's count is the flowing runs.
  auto rate = document::custom<S>(
      "shear_rate", "mean over the flowing runs of summary.shear_rate_mean; null when none flowed",
      [] { return document::detail::nullable({{"type", "number"}}); },
      [](const S& l) { return l.flowing > 0 ? num(l.shear_rate.value) : json(nullptr); },
      [](S& l, const json& j, const std::string& path) {
        l.shear_rate.value = document::detail::number(j, "shear_rate", path, Null::Allowed);
        l.shear_rate.n = l.flowing;
      });
  rate.unit = units::kShearRateUnit;
  auto err = document::custom<S>(
      "shear_rate_err", "its standard error across the flowing seeds times the Student-t factor; null below 2",
      [] { return document::detail::nullable({{"type", "number"}}); },
      [](const S& l) { return json_out::err(l.shear_rate); },
      [](S& l, const json& j, const std::string& path) {
        l.shear_rate.err = document::detail::number(j, "shear_rate_err", path, Null::Allowed);
      });
  err.unit = units::kShearRateUnit;
  static const document::Table<S> t{
      "",
      "the runs held at one stress",
      {field("stress", &S::stress, units::kStressUnit, "the held stress params.stress"),
       field("flowing", &S::flowing, "", "runs still flowing at the end"), rate, err,
       field("arrested", &S::arrested, "", "the arrested runs, by seed")}};
  return t;
}

const document::Table<StressTrajectory>& document_table(document::Tag<StressTrajectory>) {
  using T = StressTrajectory;
  static const document::Table<T> t{
      "",
      "a trajectory of held stresses (a stress and a seed) and its verdict at the threshold's hold",
      {field("stress", &T::stress, units::kStressUnit, "the held stress params.stress"),
       field("seed", &T::seed, "", "its seed"),
       field("run", &T::run, "", "its finished run of the longest hold (a file name offline, a run id in the daemon)"),
       field("hold", &T::hold, units::kTimeUnit, "that run's hold: params.time less the ramp"),
       document::choice("verdict", &T::verdict, {"arrested", "flowing", "unknown"},
                        "at the threshold's hold (unknown: it flowed to a shorter hold only)")}};
  return t;
}

const document::Table<StressBracket>& document_table(document::Tag<StressBracket>) {
  using B = StressBracket;
  static const document::Table<B> t{
      "",
      "a threshold between arrested and flowing held stresses at the longest hold of its runs (the critical "
      "force's rule, held_bracket.h: a stress is arrested when more than half of its seeds are)",
      {field("below", &B::below, units::kStressUnit, "the highest arrested level below `above`", Null::Allowed),
       field("above", &B::above, units::kStressUnit, "the lowest flowing level", Null::Allowed),
       field("hold", &B::hold, units::kTimeUnit, "the hold H the verdicts are read at: the longest of the runs",
             Null::Allowed),
       field("converged", &B::converged, "",
             "bracketed, and no trajectory at its ends has another verdict at hold H/2 than at H"),
       field("changed", &B::changed, "", "the ends' trajectories whose verdict changed from hold H/2 to H"),
       field("value", &B::value, units::kStressUnit, "(below + above) / 2 when bracketed", Null::Allowed),
       field("err", &B::err, units::kStressUnit,
             "sqrt(half_width^2 + seed_err^2), the seeds' scatter with the Student-t factor (held_bracket.h)",
             Null::Allowed),
       field("trajectories", &B::trajectories, "", "every trajectory of the start, by stress and seed")}};
  return t;
}

const document::Table<StressFlowCurve>& document_table(document::Tag<StressFlowCurve>) {
  using C = StressFlowCurve;
  auto shear_fit = document::custom<C>(
      "shear_fit", "the rate-controlled Fit document of the point's shear runs (a + b shear_rate^2); null without",
      [] { return json{{"oneOf", json::array({document::json_schema<Fit>(), json{{"type", "null"}}})}}; },
      [](const C& c) { return c.shear_fit ? *c.shear_fit : json(nullptr); },
      [](C& c, const json& j, const std::string& path) {
        const json& f = document::detail::member(j, "shear_fit", path);
        if (!f.is_null()) c.shear_fit = document::detail::object(j, "shear_fit", path);
      });
  static const document::Table<C> t{
      "StressFlowCurve",
      "the flow curve under stress control at one point (docs/analysis.md, Stress runs): null numbers are undefined",
      {key_field("phi", &PointKey::phi, "", "target packing fraction of the point"),
       key_field("eps", &PointKey::eps, units::kEnergyUnit, "rupture energy of the point"),
       key_field("L", &PointKey::L, units::kLengthUnit, "box size of the point"),
       field("from_rest", &C::from_rest, "", "levels held from rest (no ramp), by stress ascending"),
       field("after_flow", &C::after_flow, "", "levels held after a ramp down from a flowing start, by stress ascending"),
       field("sigma_y", &C::yield, "", "the static yield stress, bracketed by the levels from rest"),
       field("sigma_a_stress", &C::arrest, "", "the arrest stress under stress control, bracketed by the levels after flow"),
       field("ratio", &C::ratio, "", "sigma_y / sigma_a_stress from the brackets' values (midpoints)", Null::Allowed), shear_fit,
       field("warnings", &C::warnings, "", "sentences on what is not bracketed or left out")}};
  return t;
}

json to_json(const StressFlowCurve& c) { return document::write(c); }

StressFlowCurve stress_flow_curve_from_json(const json& j) { return document::read<StressFlowCurve>(j); }

std::string stress_table(const StressFlowCurve& c) {
  std::string out;
  char buf[200];
  std::snprintf(buf, sizeof buf, "stress-controlled flow curve at phi = %g, eps = %g, L = %g\n", c.key.phi, c.key.eps,
                c.key.L);
  out += buf;
  for (const auto& [name, levels] : {std::pair{"held from rest", &c.from_rest}, {"held after a flowing start", &c.after_flow}}) {
    if (levels->empty()) continue;
    std::snprintf(buf, sizeof buf, "%s:\n  %-10s %-12s %-12s %-8s %s\n", name, "stress", "shear_rate", "err", "flowing",
                  "arrested (seed: time)");
    out += buf;
    for (const StressLevel& l : *levels) {
      std::string arrested;
      for (const auto& a : l.arrested) {
        std::snprintf(buf, sizeof buf, "%s%llu: %.4g", arrested.empty() ? "" : ", ", static_cast<unsigned long long>(a.seed), a.time);
        arrested += buf;
      }
      std::snprintf(buf, sizeof buf, "  %-10.4g %-12s %-12s %-8d %s\n", l.stress,
                    l.flowing > 0 ? std::to_string(l.shear_rate.value).c_str() : "0 (arrested)",
                    l.shear_rate.has_err() ? std::to_string(l.shear_rate.err).c_str() : "-", l.flowing,
                    arrested.empty() ? "-" : arrested.c_str());
      out += buf;
    }
  }
  const auto bracket = [&](const char* name, const StressBracket& b) {
    std::snprintf(buf, sizeof buf, "%s in (%s, %s] %s at hold %s tau%s\n", name,
                  b.below ? std::to_string(*b.below).c_str() : "?", b.above ? std::to_string(*b.above).c_str() : "?",
                  units::kStressUnit, b.hold ? text::number(*b.hold).c_str() : "-",
                  b.converged ? ", converged" : b.closed() ? ", not converged" : "");
    out += buf;
  };
  bracket("sigma_y", c.yield);
  bracket("sigma_a_stress", c.arrest);
  if (c.ratio) {
    std::snprintf(buf, sizeof buf, "sigma_y / sigma_a_stress = %.4g (bracket midpoints)\n", *c.ratio);
    out += buf;
  }
  if (c.shear_fit) {
    const json& f = *c.shear_fit;
    if (f.contains("sigma_a") && f["sigma_a"].is_number()) {
      std::snprintf(buf, sizeof buf, "rate-controlled fit a + b shear_rate^2: a = sigma_a = %.4g +- %.2g %s\n",
                    f["sigma_a"].get<double>(), f.value("sigma_a_err", 0.0), units::kStressUnit);
      out += buf;
    }
  }
  for (const auto& w : c.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace wetgran::analysis
