#include "wetgran/analysis/fit.h"

#include <nlohmann/json.hpp>

#include "analysis/json_out.h"
#include "analysis/json_read.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;
namespace jr = json_read;

namespace {

json strings_json(const std::vector<std::string>& v) {
  json out = json::array();
  for (const auto& s : v) out.push_back(s);
  return out;
}

json to_json(const FitPoint& p) {
  return {{"shear_rate", num(p.shear_rate)},
          {"mean", num(p.mean)},
          {"stderr", num(p.err)},
          {"runs", p.runs},
          {"accepted", p.accepted},
          {"rejected", p.rejected},
          {"runs_without_accepted", p.runs_without_accepted},
          {"residual", num(p.residual)},
          {"pull", num(p.pull)}};
}

FitPoint fit_point_from_json(const json& j, const std::string& path) {
  FitPoint p;
  p.shear_rate = jr::number(j, "shear_rate", path);
  p.mean = jr::number_or_null(j, "mean", path);
  p.err = jr::number_or_null(j, "stderr", path);
  p.runs = jr::integer<int>(j, "runs", path);
  p.accepted = jr::integer<long>(j, "accepted", path);
  p.rejected = jr::integer<long>(j, "rejected", path);
  p.runs_without_accepted = jr::integer<int>(j, "runs_without_accepted", path);
  p.residual = jr::number_or_null(j, "residual", path);
  p.pull = jr::number_or_null(j, "pull", path);
  return p;
}

json to_json(const HerschelBulkleyDoc& hb) {
  if (hb.error) return {{"model", hb.model}, {"error", *hb.error}};
  return {{"model", hb.model},
          {"a", num(hb.a)},
          {"a_err", num(hb.a_err)},
          {"K", num(hb.K)},
          {"K_err", num(hb.K_err)},
          {"n", num(hb.n)},
          {"n_err", num(hb.n_err)},
          {"chi2", num(hb.chi2)},
          {"dof", hb.dof},
          {"chi2_dof", num(hb.chi2_dof)},
          {"converged", hb.converged},
          {"status", hb.status},
          {"flagged", hb.flagged},
          {"flags", strings_json(hb.flags)}};
}

HerschelBulkleyDoc herschel_bulkley_from_json(const json& j, const std::string& path) {
  HerschelBulkleyDoc hb;
  hb.model = jr::string(j, "model", path);
  hb.error = jr::optional_string(j, "error", path);
  if (hb.error) return hb;
  hb.a = jr::number_or_null(j, "a", path);
  hb.a_err = jr::number_or_null(j, "a_err", path);
  hb.K = jr::number_or_null(j, "K", path);
  hb.K_err = jr::number_or_null(j, "K_err", path);
  hb.n = jr::number_or_null(j, "n", path);
  hb.n_err = jr::number_or_null(j, "n_err", path);
  hb.chi2 = jr::number_or_null(j, "chi2", path);
  hb.dof = jr::integer<int>(j, "dof", path);
  hb.chi2_dof = jr::number_or_null(j, "chi2_dof", path);
  hb.converged = jr::boolean(j, "converged", path);
  hb.status = jr::string(j, "status", path);
  hb.flagged = jr::boolean(j, "flagged", path);
  hb.flags = jr::strings(j, "flags", path);
  return hb;
}

json to_json(const ComponentFit& c) {
  json points = json::array();
  for (const auto& p : c.points) points.push_back(to_json(p));
  return {{"model", c.model},
          {"a", num(c.a)},
          {"a_err", num(c.a_err)},
          {"b", num(c.b)},
          {"b_err", num(c.b_err)},
          {"cov_ab", num(c.cov_ab)},
          {"chi2", num(c.chi2)},
          {"dof", c.dof},
          {"chi2_dof", num(c.chi2_dof)},
          {"points", std::move(points)},
          {"herschel_bulkley", to_json(c.herschel_bulkley)}};
}

ComponentFit component_from_json(const json& j, const std::string& path) {
  ComponentFit c;
  c.model = jr::string(j, "model", path);
  c.a = jr::number_or_null(j, "a", path);
  c.a_err = jr::number_or_null(j, "a_err", path);
  c.b = jr::number_or_null(j, "b", path);
  c.b_err = jr::number_or_null(j, "b_err", path);
  c.cov_ab = jr::number_or_null(j, "cov_ab", path);
  c.chi2 = jr::number_or_null(j, "chi2", path);
  c.dof = jr::integer<int>(j, "dof", path);
  c.chi2_dof = jr::number_or_null(j, "chi2_dof", path);
  const json& points = jr::array(j, "points", path);
  for (std::size_t i = 0; i < points.size(); ++i)
    c.points.push_back(fit_point_from_json(points[i], jr::at(path, "points", i)));
  c.herschel_bulkley =
      herschel_bulkley_from_json(jr::object(j, "herschel_bulkley", path), jr::join(path, "herschel_bulkley"));
  return c;
}

json to_json(const ShearRateEntry& r) {
  json j = {{"shear_rate", num(r.shear_rate)},
            {"fitted", r.fitted()},
            {"runs_ok", r.runs_ok},
            {"runs_with_accepted", r.runs_with_accepted},
            {"runs_without_accepted", r.runs_without_accepted},
            {"runs_failed", r.runs_failed},
            {"accepted", r.accepted},
            {"rejected", r.rejected},
            {"shear_band_probability", num(r.shear_band_probability)},
            {"shear_band_probability_err", num(r.shear_band_probability_err)},
            {"nu_measured", num(r.nu_measured)},
            {"nu_measured_err", num(r.nu_measured_err)},
            {"run_ids", strings_json(r.run_ids)}};
  if (r.excluded_because) j["excluded_because"] = *r.excluded_because;
  return j;
}

ShearRateEntry shear_rate_from_json(const json& j, const std::string& path) {
  ShearRateEntry r;
  r.shear_rate = jr::number(j, "shear_rate", path);
  r.runs_ok = jr::integer<int>(j, "runs_ok", path);
  r.runs_with_accepted = jr::integer<int>(j, "runs_with_accepted", path);
  r.runs_without_accepted = jr::integer<int>(j, "runs_without_accepted", path);
  r.runs_failed = jr::integer<int>(j, "runs_failed", path);
  r.accepted = jr::integer<long>(j, "accepted", path);
  r.rejected = jr::integer<long>(j, "rejected", path);
  r.shear_band_probability = jr::number_or_null(j, "shear_band_probability", path);
  r.shear_band_probability_err = jr::number_or_null(j, "shear_band_probability_err", path);
  r.nu_measured = jr::number_or_null(j, "nu_measured", path);
  r.nu_measured_err = jr::number_or_null(j, "nu_measured_err", path);
  r.run_ids = jr::strings(j, "run_ids", path);
  r.excluded_because = jr::optional_string(j, "excluded_because", path);
  if (jr::boolean(j, "fitted", path) != r.fitted())
    throw ValidationError(jr::join(path, "fitted"), "must be false exactly when excluded_because is given", "");
  return r;
}

std::array<double, 2> interval_from_json(const json& j, const std::string& key, const std::string& path) {
  const json& a = jr::array(j, key, path);
  if (a.size() != 2) throw ValidationError(jr::join(path, key), "must be [lo, hi]", "two numbers or nulls");
  return {jr::number_or_null(json{{"lo", a[0]}}, "lo", jr::at(path, key, 0)),
          jr::number_or_null(json{{"hi", a[1]}}, "hi", jr::at(path, key, 1))};
}

json to_json(const BootstrapDoc& b) {
  return {{"method", b.method},
          {"replicas", b.replicas},
          {"seed", b.seed},
          {"mean", num(b.mean)},
          {"sd", num(b.sd)},
          {"ci68", {num(b.ci68[0]), num(b.ci68[1])}},
          {"ci95", {num(b.ci95[0]), num(b.ci95[1])}},
          {"degenerate_resamples", b.degenerate_resamples}};
}

BootstrapDoc bootstrap_from_json(const json& j, const std::string& path) {
  BootstrapDoc b;
  b.method = jr::string(j, "method", path);
  b.replicas = jr::integer<int>(j, "replicas", path);
  b.seed = jr::integer<std::uint64_t>(j, "seed", path);
  b.mean = jr::number_or_null(j, "mean", path);
  b.sd = jr::number_or_null(j, "sd", path);
  b.ci68 = interval_from_json(j, "ci68", path);
  b.ci95 = interval_from_json(j, "ci95", path);
  b.degenerate_resamples = jr::integer<int>(j, "degenerate_resamples", path);
  return b;
}

json to_json(const ErrorVsCpuDoc& e) {
  json points = json::array();
  for (const auto& p : e.points)
    points.push_back({{"runs_per_rate", p.runs_per_rate},
                      {"runs", p.runs},
                      {"effective_dof", num(p.effective_dof)},
                      {"cpu_seconds", num(p.cpu_seconds)},
                      {"sigma_a", num(p.sigma_a)},
                      {"sigma_a_err", num(p.sigma_a_err)}});
  json out = {{"method", e.method},
              {"points", std::move(points)},
              {"cpu_seconds_spent", num(e.cpu_seconds_spent)},
              {"coefficient", num(e.coefficient)},
              {"cpu_seconds_to_5pct", num(e.cpu_seconds_to_5pct)},
              {"cpu_seconds_to_1pct", num(e.cpu_seconds_to_1pct)}};
  if (e.note) out["note"] = *e.note;
  return out;
}

ErrorVsCpuDoc error_vs_cpu_from_json(const json& j, const std::string& path) {
  ErrorVsCpuDoc e;
  e.method = jr::string(j, "method", path);
  const json& points = jr::array(j, "points", path);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = jr::at(path, "points", i);
    ErrorVsCpuEntry p;
    p.runs_per_rate = jr::integer<int>(points[i], "runs_per_rate", at);
    p.runs = jr::integer<int>(points[i], "runs", at);
    p.effective_dof = jr::number_or_null(points[i], "effective_dof", at);
    p.cpu_seconds = jr::number_or_null(points[i], "cpu_seconds", at);
    p.sigma_a = jr::number_or_null(points[i], "sigma_a", at);
    p.sigma_a_err = jr::number_or_null(points[i], "sigma_a_err", at);
    e.points.push_back(p);
  }
  e.cpu_seconds_spent = jr::number_or_null(j, "cpu_seconds_spent", path);
  e.coefficient = jr::number_or_null(j, "coefficient", path);
  e.cpu_seconds_to_5pct = jr::number_or_null(j, "cpu_seconds_to_5pct", path);
  e.cpu_seconds_to_1pct = jr::number_or_null(j, "cpu_seconds_to_1pct", path);
  e.note = jr::optional_string(j, "note", path);
  return e;
}

json to_json(const TheoryDoc& t) {
  json out = {{"formula", t.formula}, {"B", num(t.B)},     {"B_err", num(t.B_err)}, {"phi_rcp", num(t.phi_rcp)},
              {"phi", num(t.phi)},    {"defined", t.defined}, {"nu_measured_method", t.nu_measured_method},
              {"nu_measured", num(t.nu_measured)}, {"nu_measured_err", num(t.nu_measured_err)}};
  if (t.nu_measured_note)
    out["nu_measured_note"] = *t.nu_measured_note;
  else
    out["nu_measured_chi2_dof"] = num(t.nu_measured_chi2_dof);
  if (t.reason) out["reason"] = *t.reason;
  out["nu"] = num(t.nu);
  out["sigma_a_pred"] = num(t.sigma_a_pred);
  out["ratio_na"] = num(t.ratio_na);
  out["ratio_na_err"] = num(t.ratio_na_err);
  out["ratio_phi"] = num(t.ratio_phi);
  out["ratio_phi_err"] = num(t.ratio_phi_err);
  if (!t.defined) return out;
  out["nu_err_sys"] = num(t.nu_err_sys);
  out["nu_at_phi_actual"] = num(t.nu_at_phi_actual);
  out["sigma_a_pred_err_sys"] = num(t.sigma_a_pred_err_sys);
  out["ratio_na_err_sys"] = num(t.ratio_na_err_sys);
  out["ratio_na_err_total"] = num(t.ratio_na_err_total);
  out["ratio_phi_err_sys"] = num(t.ratio_phi_err_sys);
  out["ratio_phi_err_total"] = num(t.ratio_phi_err_total);
  out["propagated"] = t.propagated;
  return out;
}

TheoryDoc theory_from_json(const json& j, const std::string& path) {
  TheoryDoc t;
  t.formula = jr::string(j, "formula", path);
  t.B = jr::number(j, "B", path);
  t.B_err = jr::number(j, "B_err", path);
  t.phi_rcp = jr::number(j, "phi_rcp", path);
  t.phi = jr::number(j, "phi", path);
  t.defined = jr::boolean(j, "defined", path);
  t.nu_measured_method = jr::string(j, "nu_measured_method", path);
  t.nu_measured = jr::number_or_null(j, "nu_measured", path);
  t.nu_measured_err = jr::number_or_null(j, "nu_measured_err", path);
  t.nu_measured_note = jr::optional_string(j, "nu_measured_note", path);
  if (!t.nu_measured_note) t.nu_measured_chi2_dof = jr::number_or_null(j, "nu_measured_chi2_dof", path);
  t.reason = jr::optional_string(j, "reason", path);
  t.nu = jr::number_or_null(j, "nu", path);
  t.sigma_a_pred = jr::number_or_null(j, "sigma_a_pred", path);
  t.ratio_na = jr::number_or_null(j, "ratio_na", path);
  t.ratio_na_err = jr::number_or_null(j, "ratio_na_err", path);
  t.ratio_phi = jr::number_or_null(j, "ratio_phi", path);
  t.ratio_phi_err = jr::number_or_null(j, "ratio_phi_err", path);
  if (!t.defined) return t;
  t.nu_err_sys = jr::number_or_null(j, "nu_err_sys", path);
  t.nu_at_phi_actual = jr::number_or_null(j, "nu_at_phi_actual", path);
  t.sigma_a_pred_err_sys = jr::number_or_null(j, "sigma_a_pred_err_sys", path);
  t.ratio_na_err_sys = jr::number_or_null(j, "ratio_na_err_sys", path);
  t.ratio_na_err_total = jr::number_or_null(j, "ratio_na_err_total", path);
  t.ratio_phi_err_sys = jr::number_or_null(j, "ratio_phi_err_sys", path);
  t.ratio_phi_err_total = jr::number_or_null(j, "ratio_phi_err_total", path);
  t.propagated = jr::string(j, "propagated", path);
  return t;
}

}  // namespace

std::map<std::string, std::string> fit_units() {
  return {{"stress", "F_c/D"},
          {"shear_rate", "1/tau"},
          {"b", "F_c tau^2/D"},
          {"K", "F_c tau^n/D"},
          {"eps", "F_c D"},
          {"L", "D"},
          {"n_a", "1/D^2"},
          {"nu", "ruptures per disk per unit strain"},
          {"cpu_seconds", "s"},
          {"error_vs_cpu.coefficient", "F_c/D s^(1/2)"},
          {"probability", "fraction of snapshots"}};
}

json to_json(const Fit& f) {
  json doc;
  doc["schema_version"] = kFitSchemaVersion;
  doc["kind"] = kFitKind;
  doc["units"] = f.units;
  doc["phi"] = num(f.phi);
  doc["eps"] = num(f.eps);
  doc["L"] = num(f.L);
  doc["filter"] = to_json(f.filter);
  doc["n_a"] = num(f.n_a);
  doc["phi_actual"] = num(f.phi_actual);
  doc["runs"] = {{"total", f.runs.total},
                 {"ok", f.runs.ok},
                 {"failed", f.runs.failed},
                 {"used", f.runs.used},
                 {"without_accepted", f.runs.without_accepted},
                 {"superseded", f.runs.superseded},
                 {"options", to_json(f.runs.options)}};
  doc["snapshots"] = {{"accepted", f.snapshots_accepted}, {"rejected", f.snapshots_rejected}};
  doc["shear_rate_window"] = {{"min", num(f.shear_rate_min)}, {"max", num(f.shear_rate_max)}};
  doc["run_ids"] = strings_json(f.run_ids);
  if (!f.engine_versions.empty()) doc["engine_versions"] = strings_json(f.engine_versions);  // none: an older document
  json rates = json::array();
  for (const auto& r : f.shear_rates) rates.push_back(to_json(r));
  doc["shear_rates"] = std::move(rates);
  json components = json::object();
  for (Component c : kComponents) components[to_string(c)] = to_json(f.component(c));
  doc["components"] = std::move(components);
  doc["sigma_a"] = num(f.sigma_a);
  doc["sigma_a_err"] = num(f.sigma_a_err);
  doc["sigma_a_method"] = f.sigma_a_method;
  doc["sigma_a_bootstrap"] = f.sigma_a_bootstrap ? to_json(*f.sigma_a_bootstrap) : json(nullptr);
  doc["theory"] = to_json(f.theory);
  doc["shear_band_probability"] = num(f.shear_band_probability);
  doc["shear_band_probability_err"] = num(f.shear_band_probability_err);
  doc["error_vs_cpu"] = to_json(f.error_vs_cpu);
  doc["warnings"] = strings_json(f.warnings);
  return doc;
}

Fit fit_from_json(const json& j) {
  const std::string top;
  Fit f;
  jr::expect_integer(j, "schema_version", top, kFitSchemaVersion);
  jr::expect_string(j, "kind", top, kFitKind);
  const json& units = jr::object(j, "units", top);
  for (const auto& [k, v] : units.items()) f.units[k] = jr::string(units, k, "units");
  f.phi = jr::number(j, "phi", top);
  f.eps = jr::number(j, "eps", top);
  f.L = jr::number(j, "L", top);
  f.filter = filter_options_from_json(jr::object(j, "filter", top));
  f.n_a = jr::number_or_null(j, "n_a", top);
  f.phi_actual = jr::number_or_null(j, "phi_actual", top);
  const json& runs = jr::object(j, "runs", top);
  f.runs.total = jr::integer<int>(runs, "total", "runs");
  f.runs.ok = jr::integer<int>(runs, "ok", "runs");
  f.runs.failed = jr::integer<int>(runs, "failed", "runs");
  f.runs.used = jr::integer<int>(runs, "used", "runs");
  f.runs.without_accepted = jr::integer<int>(runs, "without_accepted", "runs");
  if (runs.contains("superseded")) f.runs.superseded = jr::integer<int>(runs, "superseded", "runs");
  if (runs.contains("options"))
    f.runs.options = option_choice_from_json(jr::object(runs, "options", "runs"), "runs.options");
  const json& snapshots = jr::object(j, "snapshots", top);
  f.snapshots_accepted = jr::integer<long>(snapshots, "accepted", "snapshots");
  f.snapshots_rejected = jr::integer<long>(snapshots, "rejected", "snapshots");
  const json& window = jr::object(j, "shear_rate_window", top);
  f.shear_rate_min = jr::number(window, "min", "shear_rate_window");
  f.shear_rate_max = jr::number(window, "max", "shear_rate_window");
  f.run_ids = jr::strings(j, "run_ids", top);
  if (j.contains("engine_versions")) f.engine_versions = jr::strings(j, "engine_versions", top);
  const json& rates = jr::array(j, "shear_rates", top);
  for (std::size_t i = 0; i < rates.size(); ++i)
    f.shear_rates.push_back(shear_rate_from_json(rates[i], jr::at(top, "shear_rates", i)));
  const json& components = jr::object(j, "components", top);
  for (Component c : kComponents)
    f.component(c) = component_from_json(jr::object(components, to_string(c), "components"),
                                         std::string("components.") + to_string(c));
  f.sigma_a = jr::number_or_null(j, "sigma_a", top);
  f.sigma_a_err = jr::number_or_null(j, "sigma_a_err", top);
  if (j.contains("sigma_a_method")) f.sigma_a_method = jr::string(j, "sigma_a_method", top);
  if (const json& b = jr::member(j, "sigma_a_bootstrap", top); !b.is_null())
    f.sigma_a_bootstrap = bootstrap_from_json(jr::object(j, "sigma_a_bootstrap", top), "sigma_a_bootstrap");
  f.theory = theory_from_json(jr::object(j, "theory", top), "theory");
  f.shear_band_probability = jr::number_or_null(j, "shear_band_probability", top);
  f.shear_band_probability_err = jr::number_or_null(j, "shear_band_probability_err", top);
  f.error_vs_cpu = error_vs_cpu_from_json(jr::object(j, "error_vs_cpu", top), "error_vs_cpu");
  f.warnings = jr::strings(j, "warnings", top);
  return f;
}

}  // namespace wetgran::analysis
