#include "wetgran/analysis/stress_flow_curve.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "analysis/json_out.h"
#include "analysis/json_read.h"
#include "wetgran/analysis/fit.h"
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
  d.after_flow = start.is_number() && jr::number(params, "ramp_time", "params") > 0 && start.get<double>() > d.stress;
  const json& arrest = jr::object(summary, "arrest", "summary");
  d.arrested = jr::boolean(arrest, "arrested", "summary.arrest");
  if (d.arrested) d.arrest_time = jr::number(arrest, "time", "summary.arrest");
  d.shear_rate_mean = jr::number(summary, "shear_rate_mean", "summary");
  return d;
}

namespace {

std::vector<StressLevel> levels_of(const std::vector<const StressDigest*>& runs) {
  std::map<double, std::vector<const StressDigest*>> by_stress;
  for (const StressDigest* d : runs) {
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

StressBracket bracket_of(const std::vector<StressLevel>& levels) {
  StressBracket b;
  for (const StressLevel& l : levels) {
    if (l.flowing == 0 && !l.arrested.empty()) b.below = l.stress;  // ascending: the highest
    if (l.arrested.empty() && l.flowing > 0 && !b.above) b.above = l.stress;
  }
  return b;
}

double midpoint(const StressBracket& b) { return 0.5 * (*b.below + *b.above); }

}  // namespace

StressFlowCurve stress_flow_curve(const PointKey& key, const std::vector<StressDigest>& runs) {
  StressFlowCurve c;
  c.key = key;
  std::vector<const StressDigest*> rest, flow;
  for (const StressDigest& d : runs)
    if (key.matches(d)) (d.after_flow ? flow : rest).push_back(&d);
  c.from_rest = levels_of(rest);
  c.after_flow = levels_of(flow);
  c.yield = bracket_of(c.from_rest);
  c.arrest = bracket_of(c.after_flow);
  for (const auto* levels : {&c.from_rest, &c.after_flow})
    for (const StressLevel& l : *levels)
      if (l.flowing > 0 && !l.arrested.empty()) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "stress %g: %d run(s) flowed and %zu arrested; it brackets neither threshold",
                      l.stress, l.flowing, l.arrested.size());
        c.warnings.push_back(buf);
      }
  if (!c.yield.closed()) c.warnings.push_back("sigma_y is not bracketed: held stresses from rest need an arrested one below a flowing one");
  if (!c.arrest.closed())
    c.warnings.push_back("sigma_a_stress is not bracketed: held stresses after a flowing start need an arrested one below a flowing one");
  if (c.yield.closed() && c.arrest.closed()) c.ratio = midpoint(c.yield) / midpoint(c.arrest);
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

const document::Table<StressBracket>& document_table(document::Tag<StressBracket>) {
  using B = StressBracket;
  static const document::Table<B> t{
      "",
      "a threshold between arrested and flowing held stresses",
      {field("below", &B::below, units::kStressUnit, "the highest level at which every run arrested", Null::Allowed),
       field("above", &B::above, units::kStressUnit, "the lowest level at which every run flowed", Null::Allowed)}};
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
       field("ratio", &C::ratio, "", "sigma_y / sigma_a_stress from the brackets' midpoints", Null::Allowed), shear_fit,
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
    std::snprintf(buf, sizeof buf, "%s in (%s, %s] %s\n", name, b.below ? std::to_string(*b.below).c_str() : "?",
                  b.above ? std::to_string(*b.above).c_str() : "?", units::kStressUnit);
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
