// Aggregation (docs/analysis.md, Aggregation): runs are the independent samples. Per run the digest
// already holds the mean of its accepted snapshots; per point (phi, eps, L, shear_rate) we take the mean
// over runs and the standard error across runs. Snapshots inside a run are correlated (a shear band
// persists), so they never count as independent samples.
#pragma once

#include <algorithm>
#include <array>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "wetgran/analysis/digest.h"

namespace wetgran::analysis {

// A mean with its standard error. err is NaN when n < 2 (no spread can be estimated).
struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double err = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
  bool has_err() const { return n >= 2; }
};

// Sample mean and standard error of the mean, sd / sqrt(n) with the (n - 1) sample variance.
Estimate mean_with_stderr(std::span<const double> samples);

// The Student-t factor that widens a standard error from n samples to a 68.27 % (one standard deviation)
// interval: the quantile t_{n-1}(0.8413); NaN for n < 2. 1.84 at n = 2, 1.32 at n = 3, 1.03 at n = 30.
inline constexpr double kOneSigmaCoverage = 0.682689492137;
double student_t_factor(int n);
// mean_with_stderr with err multiplied by student_t_factor(n): a few seeds cannot claim a tiny error.
Estimate mean_with_t_stderr(std::span<const double> samples);

// Two parameters are the same point when they agree to 1e-9 relative (they are echoes of the same input).
bool same_value(double a, double b);

// The identity of a point: one (phi, eps, L) (a flow curve over shear rates, or the cosine runs of
// one critical force).
struct PointKey {
  double phi = 0, eps = 0, L = 0;
  bool matches(double phi, double eps, double L) const;
  // "phi = 0.7, eps = 0.01, L = 18", for messages.
  std::string text() const;
  // Any digest with phi, eps and L members (RunDigest, CosineDigest).
  template <class Digest>
  bool matches(const Digest& d) const {
    return matches(d.phi, d.eps, d.L);
  }
};

// The digests of one (phi, eps, L), in input order.
template <class Digest>
struct PointGroupOf {
  PointKey key;
  std::vector<Digest> runs;
};
using PointGroup = PointGroupOf<RunDigest>;

// Groups by (phi, eps, L), sorted by L, eps, phi.
template <class Digest>
std::vector<PointGroupOf<Digest>> group_by_point(const std::vector<Digest>& runs) {
  std::vector<PointGroupOf<Digest>> groups;
  for (const auto& d : runs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.key.matches(d); });
    if (it == groups.end()) {
      groups.push_back({PointKey{d.phi, d.eps, d.L}, {}});
      it = std::prev(groups.end());
    }
    it->runs.push_back(d);
  }
  std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
    return std::tie(a.key.L, a.key.eps, a.key.phi) < std::tie(b.key.L, b.key.eps, b.key.phi);
  });
  return groups;
}

// One shear rate of one (phi, eps, L).
struct RatePoint {
  double shear_rate = 0;               // 1/tau
  std::vector<const RunDigest*> ok;    // status "ok", sorted by seed then id (points into the input)
  std::vector<const RunDigest*> used;  // the subset of `ok` with at least one accepted snapshot
  int failed = 0;                      // runs whose status is not "ok" (counted, never used)
  long accepted = 0, rejected = 0;     // snapshots over the ok runs
  std::array<Estimate, 4> stress;      // per Component, over `used` (F_c/D)
  Estimate band_probability;           // rejected fraction: mean over `ok` runs of each run's fraction
  Estimate nu_measured;                // over `ok` runs

  int runs_without_accepted() const { return static_cast<int>(ok.size() - used.size()); }
  const Estimate& stress_of(Component c) const { return stress[static_cast<int>(c)]; }
};

// Aggregates runs of one (phi, eps, L) per shear rate, sorted by shear rate. The RatePoints point into
// `runs`, which must outlive them.
std::vector<RatePoint> aggregate_by_shear_rate(std::span<const RunDigest> runs);

// The shear-band probability of a point: the mean, with equal weights, of the per-rate probabilities
// (RatePoint::band_probability) over the positive shear rates with ok runs (an unsheared box has no band to
// form), so that the value does not depend on how many runs each rate got. Its error is
// sqrt(sum_k err_k^2) / K over those K rates, NaN when a rate has fewer than 2 runs (no error of its own);
// `n` counts the runs.
Estimate band_probability(std::span<const RatePoint> rates);

// A rate with more than this many times the ok runs of another makes the point "unevenly sampled".
inline constexpr std::size_t kUnevenSamplingRatio = 3;
// The warning for a point whose positive shear rates are unevenly sampled (naming the most and the least
// sampled rate), or nothing.
std::optional<std::string> uneven_sampling_warning(std::span<const RatePoint> rates);

}  // namespace wetgran::analysis
