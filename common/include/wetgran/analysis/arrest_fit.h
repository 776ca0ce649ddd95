// The arrest-stress fit of one (phi, eps, L) (wgsim fit, GET /v1/fits): fit_point computes a Fit (fit.h).
// Works from digests only, so a query over a few hundred runs takes well under a millisecond of fitting.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wetgran/analysis/digest.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/fit.h"
#include "wetgran/analysis/theory.h"

namespace wetgran::analysis {

inline constexpr int kMinShearRates = 3;   // a + b gd^2 with a chi2 needs 3 points
inline constexpr int kMinRunsPerRate = 2;  // a standard error across runs needs 2 runs

struct FitOptions {
  FilterOptions filter;          // must equal the digests' filter (digests cannot be re-filtered)
  int bootstrap_replicas = analysis_default<int>("bootstrap");  // 0 disables the bootstrap
  std::uint64_t bootstrap_seed = 1;
  TheoryParams theory;
  // The shear-rate window of the fit (1/tau, inclusive); rates outside are listed but not fitted.
  double shear_rate_min = 0;
  double shear_rate_max = std::numeric_limits<double>::infinity();
  // false: a rate in the window with fewer than kMinRunsPerRate runs with accepted snapshots
  // is an error. true: such a rate is left out of the fit, with a warning.
  bool skip_sparse_rates = analysis_default<bool>("skip_sparse");
  // false: only the runs of the point's most common set of protocol options (option_sets.h). true: every set.
  bool mix_options = analysis_default<bool>("mix_options");
};

// Too few runs or shear rates to fit (the message names what is missing). GET /v1/fits answers 200 with
// the message in the document's `error` field (sigma_a null); wgsim fit prints it and exits 1.
// sparse_rates(): a shear rate in the window has fewer than kMinRunsPerRate usable runs, so the fit can
// be made with FitOptions::skip_sparse_rates; each front end names its own switch for that.
class InsufficientDataError : public std::invalid_argument {
 public:
  explicit InsufficientDataError(const std::string& what, bool sparse_rates = false)
      : std::invalid_argument(what), sparse_rates_(sparse_rates) {}
  bool sparse_rates() const { return sparse_rates_; }

 private:
  bool sparse_rates_;
};

// Arrest-stress fit of one (phi, eps, L) over shear rates (to_json(Fit) is the Fit document, described
// field by field in docs/analysis.md), over the runs of one set of protocol options unless opt.mix_options
// (option_sets.h; runs.options says which). Throws InsufficientDataError (a std::invalid_argument) when there
// are too few points, and std::invalid_argument when the digests span several (phi, eps, L) or were made
// with another filter than opt.filter.
Fit fit_point(const std::vector<RunDigest>& runs, const FitOptions& opt);

}  // namespace wetgran::analysis
