#include "wetgran/analysis/arrest_fit.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "analysis/json_out.h"
#include "analysis/text.h"
#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/bootstrap.h"
#include "wetgran/analysis/error_vs_cpu.h"
#include "wetgran/analysis/flow_curve_fit.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;

namespace {

constexpr double kChi2DofWarning = 3.0;  // beyond this the a + b gd^2 model misses the points

using text::number;

std::string describe(const PointKey& k) {
  return "phi = " + number(k.phi) + ", eps = " + number(k.eps) + ", L = " + number(k.L);
}

std::string describe_counts(const RatePoint& p) {
  return std::to_string(p.used.size()) + " with accepted snapshots, " + std::to_string(p.runs_without_accepted()) +
         " without, " + std::to_string(p.failed) + " failed";
}

void check_inputs(const std::vector<RunDigest>& runs, const FitOptions& opt) {
  validate(opt.filter);
  if (runs.empty()) throw InsufficientDataError("no runs to fit");
  const PointKey key{runs.front().phi, runs.front().eps, runs.front().L};
  for (const auto& d : runs)
    if (!key.matches(d))
      throw std::invalid_argument("fit_point: the runs span several points (" + describe(key) + " and " +
                                  describe(PointKey{d.phi, d.eps, d.L}) + "); fit each (phi, eps, L) on its own");
  require_filter(runs, opt.filter, "fit_point");
}

// Why a shear rate stays out of the fit. `sparse`: it is in the window but has too few runs, which is an
// error unless FitOptions::skip_sparse_rates.
struct Exclusion {
  std::string reason;
  bool sparse = false;
};

std::optional<Exclusion> exclusion(const RatePoint& p, const FitOptions& opt) {
  if (!(p.shear_rate > 0)) return Exclusion{"unsheared runs are not part of a flow curve"};
  if (p.shear_rate < opt.shear_rate_min || p.shear_rate > opt.shear_rate_max)
    return Exclusion{"outside the shear-rate window"};
  if (p.used.size() < static_cast<std::size_t>(kMinRunsPerRate))
    return Exclusion{
        "fewer than " + std::to_string(kMinRunsPerRate) + " runs with accepted snapshots (" + describe_counts(p) + ")",
        true};
  return std::nullopt;
}

// The rates that enter the fit, and the exclusion of each rate (parallel to `rates`). Throws
// InsufficientDataError with the count at every rate when the fit cannot be made.
std::vector<const RatePoint*> select_rates(const std::vector<RatePoint>& rates, const FitOptions& opt,
                                           std::vector<std::optional<Exclusion>>& excluded,
                                           std::vector<std::string>& warnings) {
  std::vector<const RatePoint*> fitted;
  std::string sparse;
  for (const auto& p : rates) {
    excluded.push_back(exclusion(p, opt));
    const auto& why = excluded.back();
    if (!why) {
      fitted.push_back(&p);
      continue;
    }
    const std::string line = "shear rate " + number(p.shear_rate) + ": " + why->reason;
    if (why->sparse && !opt.skip_sparse_rates)
      sparse += (sparse.empty() ? "" : "; ") + line;
    else
      warnings.push_back(line + " (left out of the fit)");
  }
  if (!sparse.empty())
    throw InsufficientDataError(
        "too few runs: " + sparse + " (a standard error across runs needs " + std::to_string(kMinRunsPerRate) + ")",
        true);
  if (fitted.size() < static_cast<std::size_t>(kMinShearRates)) {
    std::string have;
    for (const RatePoint* p : fitted) have += (have.empty() ? "" : ", ") + number(p->shear_rate);
    throw InsufficientDataError("too few shear rates: the fit needs at least " + std::to_string(kMinShearRates) +
                                " with " + std::to_string(kMinRunsPerRate) +
                                "+ runs with accepted snapshots each, got " + std::to_string(fitted.size()) +
                                (have.empty() ? "" : " (" + have + ")"));
  }
  for (const RatePoint* p : fitted)
    for (Component c : kComponents)
      if (!(p->stress_of(c).err > 0))
        throw InsufficientDataError("shear rate " + number(p->shear_rate) + ": the runs have identical sigma_" +
                                    to_string(c) + " means, so there is no spread to weight the fit by");
  return fitted;
}

FlowCurve curve_of(const std::vector<const RatePoint*>& rates, Component c) {
  FlowCurve curve;
  for (const RatePoint* p : rates) {
    curve.shear_rate.push_back(p->shear_rate);
    curve.value.push_back(p->stress_of(c).value);
    curve.err.push_back(p->stress_of(c).err);
  }
  return curve;
}

json herschel_bulkley_json(const FlowCurve& curve) {
  try {
    const HerschelBulkleyFit hb = fit_herschel_bulkley(curve);
    json flags = json::array();
    if (hb.n_below_1()) flags.push_back("n_below_1");
    if (hb.negative_offset()) flags.push_back("negative_offset");
    return {{"model", "a + K*shear_rate^n"},
            {"a", num(hb.a)},
            {"a_err", num(hb.a_err())},
            {"K", num(hb.K)},
            {"K_err", num(hb.K_err())},
            {"n", num(hb.n)},
            {"n_err", num(hb.n_err())},
            {"chi2", num(hb.chi2)},
            {"dof", hb.dof},
            {"chi2_dof", num(hb.chi2_dof())},
            {"converged", hb.converged},
            {"status", hb.status},
            {"flagged", hb.flagged()},
            {"flags", std::move(flags)}};
  } catch (const std::invalid_argument& e) {
    return {{"model", "a + K*shear_rate^n"}, {"error", e.what()}};
  }
}

json component_json(const std::vector<const RatePoint*>& rates, const FlowCurve& curve, const LinearFit& fit) {
  json points = json::array();
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const RatePoint& p = *rates[i];
    points.push_back({{"shear_rate", p.shear_rate},
                      {"mean", num(curve.value[i])},
                      {"stderr", num(curve.err[i])},
                      {"runs", p.used.size()},
                      {"accepted", p.accepted},
                      {"rejected", p.rejected},
                      {"runs_without_accepted", p.runs_without_accepted()},
                      {"residual", num(fit.residuals[i])},
                      {"pull", num(fit.residuals[i] / curve.err[i])}});
  }
  return {{"model", "a + b*shear_rate^2"},
          {"a", num(fit.a)},
          {"a_err", num(fit.a_err())},
          {"b", num(fit.b)},
          {"b_err", num(fit.b_err())},
          {"cov_ab", num(fit.cov_ab)},
          {"chi2", num(fit.chi2)},
          {"dof", fit.dof},
          {"chi2_dof", num(fit.chi2_dof())},
          {"points", std::move(points)},
          {"herschel_bulkley", herschel_bulkley_json(curve)}};
}

json shear_rates_json(const std::vector<RatePoint>& rates, const std::vector<std::optional<Exclusion>>& excluded) {
  json out = json::array();
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const RatePoint& p = rates[i];
    json ids = json::array();
    for (const RunDigest* d : p.used) ids.push_back(d->id);
    json r = {{"shear_rate", p.shear_rate},
              {"fitted", !excluded[i]},
              {"runs_ok", p.ok.size()},
              {"runs_with_accepted", p.used.size()},
              {"runs_without_accepted", p.runs_without_accepted()},
              {"runs_failed", p.failed},
              {"accepted", p.accepted},
              {"rejected", p.rejected},
              {"shear_band_probability", num(p.band_probability.value)},
              {"shear_band_probability_err", json_out::err(p.band_probability)},
              {"nu_measured", num(p.nu_measured.value)},
              {"nu_measured_err", json_out::err(p.nu_measured)},
              {"run_ids", std::move(ids)}};
    if (excluded[i]) r["excluded_because"] = excluded[i]->reason;
    out.push_back(std::move(r));
  }
  return out;
}

json bootstrap_json(const std::vector<const RatePoint*>& rates, const FitOptions& opt) {
  if (opt.bootstrap_replicas <= 0) return nullptr;
  std::vector<double> shear_rate;
  std::vector<std::vector<double>> samples;
  for (const RatePoint* p : rates) {
    shear_rate.push_back(p->shear_rate);
    auto& s = samples.emplace_back();
    for (const RunDigest* d : p->used) s.push_back(d->mean_xy);
  }
  const BootstrapInterval b = bootstrap_offset(shear_rate, samples, opt.bootstrap_replicas, opt.bootstrap_seed);
  return {{"method", "resampling runs with replacement at every shear rate, refitting a + b*shear_rate^2"},
          {"replicas", b.replicas},
          {"seed", b.seed},
          {"mean", num(b.mean)},
          {"sd", num(b.sd)},
          {"ci68", {num(b.lo68), num(b.hi68)}},
          {"ci95", {num(b.lo95), num(b.hi95)}},
          {"degenerate_resamples", b.degenerate}};
}

json error_vs_cpu_json(const std::vector<const RatePoint*>& rates, double sigma_a) {
  std::vector<double> shear_rate;
  std::vector<std::vector<CostedRun>> runs;
  for (const RatePoint* p : rates) {
    shear_rate.push_back(p->shear_rate);
    auto& r = runs.emplace_back();
    for (const RunDigest* d : p->ok) r.push_back({d->accepted > 0, d->mean_xy, d->cpu_seconds});
  }
  const ErrorVsCpu e = error_vs_cpu(shear_rate, runs, sigma_a);
  json points = json::array();
  for (const auto& p : e.points)
    points.push_back({{"runs_per_rate", p.runs_per_rate},
                      {"runs", p.runs},
                      {"effective_dof", num(p.effective_dof)},
                      {"cpu_seconds", num(p.cpu_seconds)},
                      {"sigma_a", num(p.sigma_a)},
                      {"sigma_a_err", num(p.sigma_a_err)}});
  json out = {{"method",
               "fits on the first k seeds at every shear rate, k = 2, 3, ...; law sigma_a_err = c / sqrt(cpu_seconds), "
               "fitted to log sigma_a_err corrected for its small-sample bias, weighted by effective_dof"},
              {"points", std::move(points)},
              {"cpu_seconds_spent", num(e.cpu_seconds_spent)},
              {"coefficient", num(e.coefficient)},
              {"cpu_seconds_to_5pct", num(e.cpu_seconds_to_5pct)},
              {"cpu_seconds_to_1pct", num(e.cpu_seconds_to_1pct)}};
  if (!e.note.empty()) out["note"] = e.note;
  return out;
}

// nu measured in the shear-rate -> 0 limit, the one the theory speaks of: the same a + b gd^2
// extrapolation as sigma_a, on the per-rate means of summary.nu_measured (ruptures grow with the rate as
// sigma_xy does, since sigma_xy = n_a nu eps in steady state). null with the reason when it cannot be fitted.
json nu_measured_json(const std::vector<const RatePoint*>& rates) {
  FlowCurve curve;
  for (const RatePoint* p : rates) {
    curve.shear_rate.push_back(p->shear_rate);
    curve.value.push_back(p->nu_measured.value);
    curve.err.push_back(p->nu_measured.has_err() ? p->nu_measured.err : 0.0);
  }
  json out = {{"nu_measured_method",
               "intercept of a + b*shear_rate^2 fitted to the per-rate means of summary.nu_measured over ok runs"}};
  try {
    const LinearFit fit = fit_quadratic(curve);
    out["nu_measured"] = num(fit.a);
    out["nu_measured_err"] = num(fit.a_err());
    out["nu_measured_chi2_dof"] = num(fit.chi2_dof());
  } catch (const std::invalid_argument& e) {
    out["nu_measured"] = nullptr;
    out["nu_measured_err"] = nullptr;
    out["nu_measured_note"] = e.what();
  }
  return out;
}

json theory_json(double sigma_a, double sigma_a_err, const PointKey& key, double n_a, double phi_actual,
                 const std::vector<const RatePoint*>& rates, const TheoryParams& params) {
  const TheoryComparison t = compare_with_theory(sigma_a, sigma_a_err, key.phi, key.eps, n_a, params);
  json out = {{"formula", "nu = -B sqrt(phi/(phi_rcp - phi)) ln(4 eps/3); sigma_a_pred = n_a nu eps"},
              {"B", params.B},
              {"B_err", params.B_err},
              {"phi_rcp", params.phi_rcp},
              {"phi", key.phi},
              {"defined", t.defined}};
  out.update(nu_measured_json(rates));
  if (!t.defined) {
    out["reason"] = t.reason;
    for (const char* k : {"nu", "sigma_a_pred", "ratio_na", "ratio_na_err", "ratio_phi", "ratio_phi_err"})
      out[k] = nullptr;
    return out;
  }
  out["nu"] = num(t.nu);
  out["nu_err_sys"] = num(t.nu_err_sys);
  // The realised packing differs from the target by the rounding of N; nu is steep near phi_rcp.
  out["nu_at_phi_actual"] =
      theory_domain_error(phi_actual, key.eps, params) ? json(nullptr) : num(nu_theory(phi_actual, key.eps, params));
  out["sigma_a_pred"] = num(t.sigma_a_pred);
  out["sigma_a_pred_err_sys"] = num(t.sigma_a_pred_err_sys);
  out["ratio_na"] = num(t.ratio_na);
  out["ratio_na_err"] = num(t.ratio_na_err);
  out["ratio_na_err_sys"] = num(t.ratio_na_err_sys);
  out["ratio_na_err_total"] = num(t.ratio_na_err_total);
  out["ratio_phi"] = num(t.ratio_phi);
  out["ratio_phi_err"] = num(t.ratio_phi_err);
  out["ratio_phi_err_sys"] = num(t.ratio_phi_err_sys);
  out["ratio_phi_err_total"] = num(t.ratio_phi_err_total);
  out["propagated"] =
      "*_err: sigma_a_err only (statistical); *_err_sys: B_err only (systematic, nu is proportional to B); "
      "*_err_total: both in quadrature; phi, eps and n_a are exact";
  return out;
}

// Seeds that occur twice at one rate usually mean one result file was given twice.
void warn_duplicates(const std::vector<RatePoint>& rates, std::vector<std::string>& warnings) {
  for (const auto& p : rates) {
    std::map<std::uint64_t, int> count;
    for (const RunDigest* d : p.ok) ++count[d->seed];
    for (const auto& [seed, n] : count)
      if (n > 1)
        warnings.push_back("shear rate " + number(p.shear_rate) + ": seed " + std::to_string(seed) + " occurs in " +
                           std::to_string(n) + " runs; each counts as an independent sample");
  }
}

// Runs of one point made with different engine options (C, strain, integrator, ...) measure different
// things; pooling them is almost always a mistake, so say which options differ.
void warn_mixed_protocols(const std::vector<RunDigest>& runs, std::vector<std::string>& warnings) {
  std::map<std::string, std::set<std::string>> values;  // option -> the values seen
  std::set<std::string> protocols;
  for (const auto& d : runs)
    if (d.ok() && !d.protocol.empty()) protocols.insert(d.protocol);
  if (protocols.size() < 2) return;
  std::vector<json> parsed;
  for (const auto& p : protocols) parsed.push_back(json::parse(p));
  for (const auto& p : parsed)
    for (const auto& [k, v] : p.items()) values[k].insert(v.dump());
  std::string differ;
  for (const auto& [k, vs] : values) {
    std::size_t seen = 0;
    for (const auto& p : parsed) seen += p.contains(k);
    if (vs.size() < 2 && seen == protocols.size()) continue;
    std::string list;
    for (const auto& v : vs) list += (list.empty() ? "" : ", ") + v;
    differ += (differ.empty() ? "" : "; ") + k + ": " + list;
  }
  warnings.push_back("the runs differ in their engine options (" + differ +
                     "): they are pooled into one fit; fit each set of options on its own");
}

json units_json() {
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

}  // namespace

json fit_point(const std::vector<RunDigest>& runs, const FitOptions& opt) {
  check_inputs(runs, opt);
  const PointKey key{runs.front().phi, runs.front().eps, runs.front().L};
  const std::vector<RatePoint> rates = aggregate_by_shear_rate(runs);
  std::vector<std::string> warnings;
  std::vector<std::optional<Exclusion>> excluded;
  const std::vector<const RatePoint*> fitted = select_rates(rates, opt, excluded, warnings);
  warn_mixed_protocols(runs, warnings);

  json doc;
  doc["schema_version"] = kFitSchemaVersion;
  doc["kind"] = "arrest_stress_fit";
  doc["units"] = units_json();
  doc["phi"] = key.phi;
  doc["eps"] = key.eps;
  doc["L"] = key.L;
  doc["filter"] = to_json(opt.filter);

  // Counts, and the realised density of the runs that entered the fit.
  int ok = 0, failed = 0, used = 0, without = 0;
  long accepted = 0, rejected = 0;
  std::vector<double> n_a, phi_actual;
  json run_ids = json::array();
  for (const auto& p : rates) {
    ok += static_cast<int>(p.ok.size());
    failed += p.failed;
    without += p.runs_without_accepted();
    accepted += p.accepted;
    rejected += p.rejected;
  }
  for (const RatePoint* p : fitted) {
    used += static_cast<int>(p->used.size());
    for (const RunDigest* d : p->ok) {
      n_a.push_back(d->n_a);
      phi_actual.push_back(d->phi_actual);
    }
    for (const RunDigest* d : p->used) run_ids.push_back(d->id);
  }
  const double n_a_mean = mean_with_stderr(n_a).value;
  const double phi_actual_mean = mean_with_stderr(phi_actual).value;
  doc["n_a"] = num(n_a_mean);
  doc["phi_actual"] = num(phi_actual_mean);
  doc["runs"] = {{"total", runs.size()}, {"ok", ok}, {"failed", failed}, {"used", used}, {"without_accepted", without}};
  doc["snapshots"] = {{"accepted", accepted}, {"rejected", rejected}};
  doc["shear_rate_window"] = {{"min", fitted.front()->shear_rate}, {"max", fitted.back()->shear_rate}};
  doc["run_ids"] = std::move(run_ids);
  doc["shear_rates"] = shear_rates_json(rates, excluded);

  json components = json::object();
  LinearFit xy;
  for (Component c : kComponents) {
    const FlowCurve curve = curve_of(fitted, c);
    const LinearFit fit = fit_quadratic(curve);
    if (c == Component::xy) xy = fit;
    components[to_string(c)] = component_json(fitted, curve, fit);
  }
  const double sigma_a = xy.a, sigma_a_err = xy.a_err();
  if (xy.chi2_dof() > kChi2DofWarning)
    warnings.push_back(
        "sigma_xy: chi2/dof = " + number(xy.chi2_dof()) +
        ": a + b*shear_rate^2 misses the points beyond their errors, which sigma_a_err does not include");
  if (components["xy"]["herschel_bulkley"].value("flagged", false))
    warnings.push_back(
        "sigma_xy: the Herschel-Bulkley fit has n < 1 or a negative offset (the failure of paper §III.C)");
  doc["components"] = std::move(components);
  doc["sigma_a"] = num(sigma_a);
  doc["sigma_a_err"] = num(sigma_a_err);
  doc["sigma_a_bootstrap"] = bootstrap_json(fitted, opt);

  doc["theory"] = theory_json(sigma_a, sigma_a_err, key, n_a_mean, phi_actual_mean, fitted, opt.theory);
  const Estimate bands = band_probability(rates);
  doc["shear_band_probability"] = num(bands.value);
  doc["shear_band_probability_err"] = json_out::err(bands);
  doc["error_vs_cpu"] = error_vs_cpu_json(fitted, sigma_a);

  if (without > 0)
    warnings.push_back(std::to_string(without) +
                       " runs had no accepted snapshot: counted in the shear-band probability, not in the means");
  if (failed > 0) warnings.push_back(std::to_string(failed) + " runs did not finish with status ok and were not used");
  warn_duplicates(rates, warnings);
  doc["warnings"] = warnings;
  return doc;
}

}  // namespace wetgran::analysis
