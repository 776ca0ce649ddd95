// Fit: the arrest-stress fit of one (phi, eps, L) as a value: the Fit document (wgsim fit, GET /v1/fits),
// described field by field in docs/analysis.md. fit_point (arrest_fit.h) computes into it;
// to_json writes the document and fit_from_json reads it back, so every layer works with these fields
// and the JSON is written and read in one place each. Units: wetgran/units.h (stress F_c/D, shear rate
// 1/tau, CPU time s). A number that is not finite (or not defined) is NaN here and null in the JSON.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wetgran/analysis/digest.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis {

inline constexpr int kFitSchemaVersion = 1;
inline constexpr char kFitKind[] = "arrest_stress_fit";

// One fitted shear rate of one component (components.*.points[]).
struct FitPoint {
  double shear_rate = 0;
  double mean = 0, err = 0;  // mean over runs, standard error across runs ("stderr")
  int runs = 0;              // runs averaged
  long accepted = 0, rejected = 0;
  int runs_without_accepted = 0;
  double residual = 0, pull = 0;  // mean - model; residual / err
};

// sigma = a + K gd^n with n free (components.*.herschel_bulkley). When the fit could not be made,
// `error` says why and the other numbers are not written.
struct HerschelBulkleyDoc {
  std::string model = "a + K*shear_rate^n";
  std::optional<std::string> error;
  double a = 0, a_err = 0, K = 0, K_err = 0, n = 0, n_err = 0, chi2 = 0;
  int dof = 0;
  double chi2_dof = 0;
  bool converged = false;
  std::string status;  // Levenberg-Marquardt's stopping reason
  bool flagged = false;
  std::vector<std::string> flags;  // "n_below_1", "negative_offset", "no_degrees_of_freedom"
};

// sigma = a + b gd^2 of one stress component (components.{xx,xy,yx,yy}).
struct ComponentFit {
  std::string model = "a + b*shear_rate^2";
  double a = 0, a_err = 0, b = 0, b_err = 0, cov_ab = 0, chi2 = 0;
  int dof = 0;
  double chi2_dof = 0;
  std::vector<FitPoint> points;
  HerschelBulkleyDoc herschel_bulkley;
};

// Every shear rate seen (shear_rates[]), fitted or not.
struct ShearRateEntry {
  double shear_rate = 0;
  int runs_ok = 0, runs_with_accepted = 0, runs_without_accepted = 0, runs_failed = 0;
  long accepted = 0, rejected = 0;
  double shear_band_probability = 0, shear_band_probability_err = 0;
  double nu_measured = 0, nu_measured_err = 0;
  std::vector<std::string> run_ids;
  std::optional<std::string> excluded_because;  // set when the rate is not fitted ("fitted": false)
  bool fitted() const { return !excluded_because; }
};

// sigma_a_bootstrap: resampling runs at every rate.
struct BootstrapDoc {
  std::string method = "resampling runs with replacement at every shear rate, refitting a + b*shear_rate^2";
  int replicas = 0;
  std::uint64_t seed = 0;
  double mean = 0, sd = 0;
  std::array<double, 2> ci68{}, ci95{};
  int degenerate_resamples = 0;
};

// error_vs_cpu.points[]: the fit on the first k seeds at every rate.
struct ErrorVsCpuEntry {
  int runs_per_rate = 0, runs = 0;
  double effective_dof = 0, cpu_seconds = 0, sigma_a = 0, sigma_a_err = 0;
};

struct ErrorVsCpuDoc {
  std::string method =
      "fits on the first k seeds at every shear rate, k = 2, 3, ...; law sigma_a_err = c / sqrt(cpu_seconds), "
      "fitted to log sigma_a_err corrected for its small-sample bias, weighted by effective_dof";
  std::vector<ErrorVsCpuEntry> points;
  double cpu_seconds_spent = 0, coefficient = 0, cpu_seconds_to_5pct = 0, cpu_seconds_to_1pct = 0;
  std::optional<std::string> note;  // why a number is missing, when one is
};

// theory: the formula next to the measurement. When `defined` is false, `reason` says why, nu,
// sigma_a_pred and the ratios are null and the systematic parts are not written.
struct TheoryDoc {
  std::string formula = "nu = -B sqrt(phi/(phi_rcp - phi)) ln(4 eps/3); sigma_a_pred = n_a nu eps";
  double B = 0, B_err = 0, phi_rcp = 0, phi = 0;
  bool defined = false;
  std::optional<std::string> reason;
  // nu measured, extrapolated to shear rate 0; when it cannot be fitted, nu_measured_note says why
  // (and nu_measured_chi2_dof is not written).
  std::string nu_measured_method =
      "intercept of a + b*shear_rate^2 fitted to the per-rate means of summary.nu_measured over ok runs";
  double nu_measured = 0, nu_measured_err = 0, nu_measured_chi2_dof = 0;
  std::optional<std::string> nu_measured_note;
  double nu = 0, sigma_a_pred = 0, ratio_na = 0, ratio_na_err = 0, ratio_phi = 0, ratio_phi_err = 0;
  // Only when defined:
  double nu_err_sys = 0, nu_at_phi_actual = 0, sigma_a_pred_err_sys = 0;
  double ratio_na_err_sys = 0, ratio_na_err_total = 0, ratio_phi_err_sys = 0, ratio_phi_err_total = 0;
  std::string propagated =
      "*_err: sigma_a_err only (statistical); *_err_sys: B_err only (systematic, nu is proportional to B); "
      "*_err_total: both in quadrature; phi, eps and n_a are exact";
};

struct FitRunCounts {
  int total = 0, ok = 0, failed = 0, used = 0, without_accepted = 0;
  // Runs of the point left out because a longer continuation of their trajectory is counted instead (the
  // service's run selection; 0 for a fit of the runs it was given).
  int superseded = 0;
  // Which set of protocol options the fit took and the sets it left out (option_sets.h); total, ok, failed,
  // used and without_accepted count the runs taken.
  OptionChoice options;
};

struct Fit {
  std::map<std::string, std::string> units;  // kind of number -> its unit
  double phi = 0, eps = 0, L = 0;
  FilterOptions filter;
  double n_a = 0, phi_actual = 0;
  FitRunCounts runs;
  long snapshots_accepted = 0, snapshots_rejected = 0;
  double shear_rate_min = 0, shear_rate_max = 0;  // of the fitted rates
  std::vector<std::string> run_ids;
  // The distinct engine versions of the runs used, sorted; "unknown" for a run whose digest has none.
  std::vector<std::string> engine_versions;
  std::vector<ShearRateEntry> shear_rates;
  std::array<ComponentFit, 4> components;  // by Component
  double sigma_a = 0, sigma_a_err = 0;
  // How sigma_a_err is estimated, and why a study's error bar on the same runs differs (sigma_a_method).
  std::string sigma_a_method =
      "sigma_a is the intercept of a + b*shear_rate^2 fitted to the rate means weighted by each rate's own "
      "standard error across runs, and sigma_a_err its standard error without a t factor; a study "
      "(POST /v1/studies) weights the rates by the within-rate relative variance pooled over all rates and "
      "multiplies by Student's t for 68.27 % coverage, so on the same runs its sigma_a and sigma_a_err differ";
  std::optional<BootstrapDoc> sigma_a_bootstrap;  // none when the bootstrap is off
  TheoryDoc theory;
  double shear_band_probability = 0, shear_band_probability_err = 0;
  ErrorVsCpuDoc error_vs_cpu;
  std::vector<std::string> warnings;

  ComponentFit& component(Component c) { return components[static_cast<int>(c)]; }
  const ComponentFit& component(Component c) const { return components[static_cast<int>(c)]; }
};

// The units map every Fit document carries.
std::map<std::string, std::string> fit_units();

// The document's tables (wetgran/support/document.h): every field once, with its unit and meaning.
const document::Table<FitPoint>& document_table(document::Tag<FitPoint>);
const document::Table<HerschelBulkleyDoc>& document_table(document::Tag<HerschelBulkleyDoc>);
const document::Table<ComponentFit>& document_table(document::Tag<ComponentFit>);
const document::Table<ShearRateEntry>& document_table(document::Tag<ShearRateEntry>);
const document::Table<BootstrapDoc>& document_table(document::Tag<BootstrapDoc>);
const document::Table<ErrorVsCpuEntry>& document_table(document::Tag<ErrorVsCpuEntry>);
const document::Table<ErrorVsCpuDoc>& document_table(document::Tag<ErrorVsCpuDoc>);
const document::Table<TheoryDoc>& document_table(document::Tag<TheoryDoc>);
const document::Table<FitRunCounts>& document_table(document::Tag<FitRunCounts>);
const document::Table<Fit>& document_table(document::Tag<Fit>);

nlohmann::json to_json(const Fit& fit);
// Reads a Fit document (members it does not know, such as the daemon's runs_done and missing, are
// ignored). Throws wetgran::ValidationError naming the JSON path of a missing or malformed field, e.g.
// "components.xy.points[2].stderr: must be a number or null".
Fit fit_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
