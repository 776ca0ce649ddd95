#include "wetgran/analysis/arrest_fit.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "analysis/text.h"
#include "wetgran/analysis/hard_disk_limit.h"
#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/bootstrap.h"
#include "wetgran/analysis/error_vs_cpu.h"
#include "wetgran/analysis/flow_curve_fit.h"
#include "wetgran/analysis/option_sets.h"

namespace wetgran::analysis {

using nlohmann::json;

namespace {

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
constexpr double kChi2DofWarning = 3.0;  // beyond this the a + b gd^2 model misses the points

using text::number;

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
      throw std::invalid_argument("fit_point: the runs span several points (" + key.text() + " and " +
                                  PointKey{d.phi, d.eps, d.L}.text() + "); fit each (phi, eps, L) on its own");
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
  const bool enough_rates = fitted.size() >= static_cast<std::size_t>(kMinShearRates);
  std::string too_few_rates;
  if (!enough_rates) {
    std::string have;
    for (const RatePoint* p : fitted) have += (have.empty() ? "" : ", ") + number(p->shear_rate);
    too_few_rates = "too few shear rates: the fit needs at least " + std::to_string(kMinShearRates) + " with " +
                    std::to_string(kMinRunsPerRate) + "+ runs with accepted snapshots each, got " +
                    std::to_string(fitted.size()) + (have.empty() ? "" : " (" + have + ")");
  }
  if (!sparse.empty()) {
    const std::string too_few_runs =
        "too few runs: " + sparse + " (a standard error across runs needs " + std::to_string(kMinRunsPerRate) + ")";
    // Leaving the sparse rates out (skip_sparse_rates) makes a fit only when enough other rates remain; else
    // the error is the missing rates, so that no front end suggests a switch that cannot help.
    if (enough_rates) throw InsufficientDataError(too_few_runs, true);
    throw InsufficientDataError(too_few_rates + "; " + too_few_runs);
  }
  if (!enough_rates) throw InsufficientDataError(too_few_rates);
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

HerschelBulkleyDoc herschel_bulkley_of(const FlowCurve& curve) {
  HerschelBulkleyDoc doc;
  try {
    const HerschelBulkleyFit hb = fit_herschel_bulkley(curve);
    if (hb.n_below_1()) doc.flags.push_back("n_below_1");
    if (hb.negative_offset()) doc.flags.push_back("negative_offset");
    if (hb.no_degrees_of_freedom()) doc.flags.push_back("no_degrees_of_freedom");
    doc.a = hb.a;
    doc.a_err = hb.a_err();
    doc.K = hb.K;
    doc.K_err = hb.K_err();
    doc.n = hb.n;
    doc.n_err = hb.n_err();
    doc.chi2 = hb.chi2;
    doc.dof = hb.dof;
    doc.chi2_dof = hb.chi2_dof();
    doc.converged = hb.converged;
    doc.status = hb.status;
    doc.flagged = hb.flagged();
  } catch (const std::invalid_argument& e) {
    doc.error = e.what();
  }
  return doc;
}

ComponentFit component_of(const std::vector<const RatePoint*>& rates, const FlowCurve& curve, const LinearFit& fit) {
  ComponentFit out;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const RatePoint& p = *rates[i];
    FitPoint q;
    q.shear_rate = p.shear_rate;
    q.mean = curve.value[i];
    q.err = curve.err[i];
    q.runs = static_cast<int>(p.used.size());
    q.accepted = p.accepted;
    q.rejected = p.rejected;
    q.runs_without_accepted = p.runs_without_accepted();
    q.residual = fit.residuals[i];
    q.pull = fit.residuals[i] / curve.err[i];
    out.points.push_back(q);
  }
  out.a = fit.a;
  out.a_err = fit.a_err();
  out.b = fit.b;
  out.b_err = fit.b_err();
  out.cov_ab = fit.cov_ab;
  out.chi2 = fit.chi2;
  out.dof = fit.dof;
  out.chi2_dof = fit.chi2_dof();
  out.herschel_bulkley = herschel_bulkley_of(curve);
  return out;
}

// The error of an estimate from fewer than 2 runs is not defined (NaN, written as null).
double err_of(const Estimate& e) { return e.has_err() ? e.err : kUndefined; }

std::vector<ShearRateEntry> shear_rates_of(const std::vector<RatePoint>& rates,
                                           const std::vector<std::optional<Exclusion>>& excluded) {
  std::vector<ShearRateEntry> out;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const RatePoint& p = rates[i];
    ShearRateEntry r;
    r.shear_rate = p.shear_rate;
    r.runs_ok = static_cast<int>(p.ok.size());
    r.runs_with_accepted = static_cast<int>(p.used.size());
    r.runs_without_accepted = p.runs_without_accepted();
    r.runs_failed = p.failed;
    r.accepted = p.accepted;
    r.rejected = p.rejected;
    r.shear_band_probability = p.band_probability.value;
    r.shear_band_probability_err = err_of(p.band_probability);
    r.nu_measured = p.nu_measured.value;
    r.nu_measured_err = err_of(p.nu_measured);
    for (const RunDigest* d : p.used) r.run_ids.push_back(d->id);
    if (excluded[i]) r.excluded_because = excluded[i]->reason;
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<BootstrapDoc> bootstrap_of(const std::vector<const RatePoint*>& rates, const FitOptions& opt) {
  if (opt.bootstrap_replicas <= 0) return std::nullopt;
  std::vector<double> shear_rate;
  std::vector<std::vector<double>> samples;
  for (const RatePoint* p : rates) {
    shear_rate.push_back(p->shear_rate);
    auto& s = samples.emplace_back();
    for (const RunDigest* d : p->used) s.push_back(d->mean_xy);
  }
  const BootstrapInterval b = bootstrap_offset(shear_rate, samples, opt.bootstrap_replicas, opt.bootstrap_seed);
  BootstrapDoc doc;
  doc.replicas = b.replicas;
  doc.seed = b.seed;
  doc.mean = b.mean;
  doc.sd = b.sd;
  doc.ci68 = {b.lo68, b.hi68};
  doc.ci95 = {b.lo95, b.hi95};
  doc.degenerate_resamples = b.degenerate;
  return doc;
}

ErrorVsCpuDoc error_vs_cpu_of(const std::vector<const RatePoint*>& rates, double sigma_a) {
  std::vector<double> shear_rate;
  std::vector<std::vector<CostedRun>> runs;
  for (const RatePoint* p : rates) {
    shear_rate.push_back(p->shear_rate);
    auto& r = runs.emplace_back();
    for (const RunDigest* d : p->ok) r.push_back({d->accepted > 0, d->mean_xy, d->cpu_seconds});
  }
  const ErrorVsCpu e = error_vs_cpu(shear_rate, runs, sigma_a);
  ErrorVsCpuDoc doc;
  for (const auto& p : e.points)
    doc.points.push_back({p.runs_per_rate, p.runs, p.effective_dof, p.cpu_seconds, p.sigma_a, p.sigma_a_err});
  doc.cpu_seconds_spent = e.cpu_seconds_spent;
  doc.coefficient = e.coefficient.value_or(kUndefined);
  doc.cpu_seconds_to_5pct = e.cpu_seconds_to_5pct.value_or(kUndefined);
  doc.cpu_seconds_to_1pct = e.cpu_seconds_to_1pct.value_or(kUndefined);
  if (!e.note.empty()) doc.note = e.note;
  return doc;
}

// nu measured in the shear-rate -> 0 limit, the one the theory speaks of: the same a + b gd^2
// extrapolation as sigma_a, on the per-rate means of summary.nu_measured (ruptures grow with the rate as
// sigma_xy does, since sigma_xy = n_a nu eps in steady state). Undefined with the reason when it cannot
// be fitted.
void measure_nu(const std::vector<const RatePoint*>& rates, TheoryDoc& out) {
  FlowCurve curve;
  for (const RatePoint* p : rates) {
    curve.shear_rate.push_back(p->shear_rate);
    curve.value.push_back(p->nu_measured.value);
    curve.err.push_back(p->nu_measured.has_err() ? p->nu_measured.err : 0.0);
  }
  try {
    const LinearFit fit = fit_quadratic(curve);
    out.nu_measured = fit.a;
    out.nu_measured_err = fit.a_err();
    out.nu_measured_chi2_dof = fit.chi2_dof();
  } catch (const std::invalid_argument& e) {
    out.nu_measured = kUndefined;
    out.nu_measured_err = kUndefined;
    out.nu_measured_note = e.what();
  }
}

TheoryDoc theory_of(double sigma_a, double sigma_a_err, const PointKey& key, double n_a, double phi_actual,
                    const std::vector<const RatePoint*>& rates, const TheoryParams& params) {
  const TheoryComparison t = compare_with_theory(sigma_a, sigma_a_err, key.phi, key.eps, n_a, params);
  TheoryDoc out;
  out.B = params.B;
  out.B_err = params.B_err;
  out.phi_rcp = params.phi_rcp;
  out.phi = key.phi;
  out.defined = t.defined;
  measure_nu(rates, out);
  if (!t.defined) {
    out.reason = t.reason;
    out.nu = out.sigma_a_pred = out.ratio_na = out.ratio_na_err = out.ratio_phi = out.ratio_phi_err = kUndefined;
    return out;
  }
  out.nu = t.nu;
  out.nu_err_sys = t.nu_err_sys;
  // The realised packing differs from the target by the rounding of N; nu is steep near phi_rcp.
  out.nu_at_phi_actual =
      theory_domain_error(phi_actual, key.eps, params) ? kUndefined : nu_theory(phi_actual, key.eps, params);
  out.sigma_a_pred = t.sigma_a_pred;
  out.sigma_a_pred_err_sys = t.sigma_a_pred_err_sys;
  out.ratio_na = t.ratio_na;
  out.ratio_na_err = t.ratio_na_err;
  out.ratio_na_err_sys = t.ratio_na_err_sys;
  out.ratio_na_err_total = t.ratio_na_err_total;
  out.ratio_phi = t.ratio_phi;
  out.ratio_phi_err = t.ratio_phi_err;
  out.ratio_phi_err_sys = t.ratio_phi_err_sys;
  out.ratio_phi_err_total = t.ratio_phi_err_total;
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
// things; when mix_options pools them anyway, say which options differ.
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
                     "): they are pooled into one fit, as mix_options asks");
}

// The engine versions of the runs used. Runs of two versions may differ in what was simulated or how it
// was recorded (docs/engine.md, Engine version): say so.
std::vector<std::string> engine_versions_of(const std::vector<const RatePoint*>& fitted,
                                            std::vector<std::string>& warnings) {
  std::set<std::string> versions;
  for (const RatePoint* p : fitted)
    for (const RunDigest* d : p->used) versions.insert(d->engine_version.empty() ? "unknown" : d->engine_version);
  std::vector<std::string> out(versions.begin(), versions.end());
  if (out.size() > 1) {
    std::string list;
    for (const auto& v : out) list += (list.empty() ? "" : ", ") + v;
    warnings.push_back("the runs were made by different engine versions (" + list +
                       "): they are pooled into one fit; refit with the runs of one version");
  }
  return out;
}

// Counts, and the realised density of the runs that entered the fit.
void count_runs(const std::vector<RatePoint>& rates, const std::vector<const RatePoint*>& fitted, Fit& fit) {
  FitRunCounts& counts = fit.runs;
  std::vector<double> n_a, phi_actual;
  for (const auto& p : rates) {
    counts.ok += static_cast<int>(p.ok.size());
    counts.failed += p.failed;
    counts.without_accepted += p.runs_without_accepted();
    fit.snapshots_accepted += p.accepted;
    fit.snapshots_rejected += p.rejected;
  }
  for (const RatePoint* p : fitted) {
    counts.used += static_cast<int>(p->used.size());
    for (const RunDigest* d : p->ok) {
      n_a.push_back(d->n_a);
      phi_actual.push_back(d->phi_actual);
    }
    for (const RunDigest* d : p->used) fit.run_ids.push_back(d->id);
  }
  fit.n_a = mean_with_stderr(n_a).value;
  fit.phi_actual = mean_with_stderr(phi_actual).value;
}

// The quadratic fit of each stress component; sigma_a and its error are sigma_xy's, with warnings when that
// fit misses its points or its Herschel-Bulkley fit fails.
void fit_components(const std::vector<const RatePoint*>& fitted, Fit& fit) {
  LinearFit xy;
  for (Component c : kComponents) {
    const FlowCurve curve = curve_of(fitted, c);
    const LinearFit f = fit_quadratic(curve);
    if (c == Component::xy) xy = f;
    fit.component(c) = component_of(fitted, curve, f);
  }
  fit.sigma_a = xy.a;
  fit.sigma_a_err = xy.a_err();
  if (xy.chi2_dof() > kChi2DofWarning)
    fit.warnings.push_back(
        "sigma_xy: chi2/dof = " + number(xy.chi2_dof()) +
        ": a + b*shear_rate^2 misses the points beyond their errors, which sigma_a_err does not include");
  // The interpolation of 3 rates is flagged in the document but is no failure of the data: no warning.
  const auto& hb_flags = fit.component(Component::xy).herschel_bulkley.flags;
  if (std::ranges::any_of(hb_flags, [](const std::string& f) { return f == "n_below_1" || f == "negative_offset"; }))
    fit.warnings.push_back(
        "sigma_xy: the Herschel-Bulkley fit has n < 1 or a negative offset (the failure of paper §III.C)");
}

// The runs that did not enter the means: without an accepted snapshot, failed, or repeated seeds.
void warn_unused_runs(const std::vector<RatePoint>& rates, const FitRunCounts& counts,
                      std::vector<std::string>& warnings) {
  if (counts.without_accepted > 0)
    warnings.push_back(std::to_string(counts.without_accepted) +
                       " runs had no accepted snapshot: counted in the shear-band probability, not in the means");
  if (counts.failed > 0)
    warnings.push_back(std::to_string(counts.failed) + " runs did not finish with status ok and were not used");
  warn_duplicates(rates, warnings);
}

// The fit of runs of one option set (or of every set, when mixed).
Fit fit_runs(const std::vector<RunDigest>& runs, const FitOptions& opt) {
  const PointKey key{runs.front().phi, runs.front().eps, runs.front().L};
  const std::vector<RatePoint> rates = aggregate_by_shear_rate(runs);
  Fit fit;
  std::vector<std::optional<Exclusion>> excluded;
  const std::vector<const RatePoint*> fitted = select_rates(rates, opt, excluded, fit.warnings);
  warn_mixed_protocols(runs, fit.warnings);

  fit.units = fit_units();
  fit.phi = key.phi;
  fit.eps = key.eps;
  fit.L = key.L;
  fit.filter = opt.filter;

  fit.runs.total = static_cast<int>(runs.size());
  count_runs(rates, fitted, fit);
  fit.engine_versions = engine_versions_of(fitted, fit.warnings);
  fit.shear_rate_min = fitted.front()->shear_rate;
  fit.shear_rate_max = fitted.back()->shear_rate;
  fit.shear_rates = shear_rates_of(rates, excluded);

  fit_components(fitted, fit);
  fit.sigma_a_bootstrap = bootstrap_of(fitted, opt);

  fit.theory = theory_of(fit.sigma_a, fit.sigma_a_err, key, fit.n_a, fit.phi_actual, fitted, opt.theory);
  const Estimate bands = band_probability(rates);
  fit.shear_band_probability = bands.value;
  fit.shear_band_probability_err = err_of(bands);
  if (auto w = uneven_sampling_warning(rates)) fit.warnings.push_back(*w);
  fit.error_vs_cpu = error_vs_cpu_of(fitted, fit.sigma_a);

  warn_unused_runs(rates, fit.runs, fit.warnings);
  return fit;
}

// The hard-disk limit (hard_disk_limit.h) of each set of protocol options among the runs fitted (one
// unless mixed): its C and alpha at the point's eps.
void warn_hard_disk_limit(const std::vector<RunDigest>& runs, std::vector<std::string>& warnings) {
  std::set<std::string> sets;
  for (const auto& d : runs)
    if (!d.protocol.empty()) sets.insert(d.protocol);
  for (const auto& set : sets) {
    if (auto w = hard_disk_warning(runs.front().eps, json::parse(set))) warnings.push_back(*w);
  }
}

}  // namespace

Fit fit_point(const std::vector<RunDigest>& runs, const FitOptions& opt) {
  check_inputs(runs, opt);
  OptionChoice choice;
  const std::vector<RunDigest> taken = choose_option_set(runs, opt.mix_options, choice);
  const std::string left_out = choice.others.empty() ? "" : left_out_warning(choice, "runs.options.other_sets");
  Fit fit;
  try {
    fit = fit_runs(taken, opt);
  } catch (const InsufficientDataError& e) {
    // Too few runs of the set taken: say that the others were left out, as they may be the runs expected.
    if (left_out.empty()) throw;
    throw InsufficientDataError(std::string(e.what()) + "; " + left_out, e.sparse_rates());
  }
  if (!left_out.empty()) fit.warnings.push_back(left_out);
  warn_hard_disk_limit(taken, fit.warnings);
  fit.runs.options = std::move(choice);
  return fit;
}

}  // namespace wetgran::analysis
