// Analysis layer: uniform-shear filter, per-run digests, arrest-stress fits, theory, shear-band
// probabilities, error against CPU time (SPEC §3). Works on the result JSON that wgsim writes
// (docs/result-format.md), so the same code serves `wgsim fit` and the daemon's /v1/fits, /v1/shear-bands.
//
// Two stages, so the daemon never re-parses full results on a query:
//   1. digest_run(result JSON, options) -> RunDigest: a few numbers per run (accepted-snapshot means, counts).
//   2. fit_point / shear_bands on many digests -> JSON documents.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wetgran::analysis {

enum class FilterMode { Local, Amplitude };  // SPEC §3: "local" (default) or "amplitude"

struct FilterOptions {
  FilterMode mode = FilterMode::Local;
  double threshold = 0.3;   // relative deviation allowed
  bool use_window = false;  // filter and average window-averaged snapshots instead of instantaneous ones
};

struct FitOptions {
  FilterOptions filter;
  int bootstrap_replicas = 200;
  std::uint64_t bootstrap_seed = 1;
};

// Parse "local"/"amplitude" etc.; throws wetgran::ValidationError naming the field.
FilterMode filter_mode_from_string(const std::string& s);
std::string to_string(FilterMode m);

// One run, reduced for the analysis under one FilterOptions.
struct RunDigest {
  std::string id;  // run id (daemon) or file name (wgsim fit)
  double phi = 0, eps = 0, L = 0, shear_rate = 0;
  std::uint64_t seed = 0;
  int N = 0;
  double n_a = 0, phi_actual = 0, cpu_seconds = 0;
  int accepted = 0, rejected = 0;                      // snapshots
  double mean_xx = 0, mean_xy = 0, mean_yx = 0, mean_yy = 0;  // over accepted snapshots (valid if accepted > 0)
  double nu_measured = 0;
};

RunDigest digest_run(const nlohmann::json& result, const FilterOptions& opt, std::string id);
nlohmann::json to_json(const RunDigest& d);
RunDigest digest_from_json(const nlohmann::json& j);

// Per-snapshot filter decision on one 10-stripe v_y profile. True = accepted (uniform shear).
bool accept_profile(const std::vector<double>& v_y, double shear_rate, double L, const FilterOptions& opt);

// Arrest-stress fit of one (phi, eps, L) over shear rates: the "Fit" document of SPEC §5.
// Throws std::invalid_argument with a clear message when there are too few points.
nlohmann::json fit_point(const std::vector<RunDigest>& runs, const FitOptions& opt);

// Shear-band probability per (phi, eps, L) and per shear rate.
nlohmann::json shear_bands(const std::vector<RunDigest>& runs, const FilterOptions& opt);

}  // namespace wetgran::analysis
