#include "wetgran/analysis/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/flow_curve_fit.h"

namespace wetgran::analysis {

namespace {

// Linear interpolation between order statistics (the "type 7" quantile of R and numpy).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const auto hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

BootstrapInterval bootstrap_offset(const std::vector<double>& shear_rate,
                                   const std::vector<std::vector<double>>& samples, int replicas, std::uint64_t seed,
                                   double exponent) {
  if (replicas < 1) throw std::invalid_argument("bootstrap: needs at least one replica");
  if (samples.size() != shear_rate.size()) throw std::invalid_argument("bootstrap: one sample list per shear rate");
  std::vector<double> full_err(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].size() < 2) throw std::invalid_argument("bootstrap: every shear rate needs at least 2 runs");
    full_err[i] = mean_with_stderr(samples[i]).err;
  }

  BootstrapInterval out;
  out.replicas = replicas;
  out.seed = seed;
  std::mt19937_64 rng(seed);
  FlowCurve curve{shear_rate, std::vector<double>(samples.size()), std::vector<double>(samples.size())};
  std::vector<double> draw, offsets;
  offsets.reserve(static_cast<std::size_t>(replicas));
  for (int r = 0; r < replicas; ++r) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      std::uniform_int_distribution<std::size_t> pick(0, samples[i].size() - 1);
      draw.resize(samples[i].size());
      for (double& x : draw) x = samples[i][pick(rng)];
      const Estimate e = mean_with_stderr(draw);
      curve.value[i] = e.value;
      // All draws of one run: no spread to weight by (and the rounding of the mean would leave a ~1e-17
      // error that swamps the fit). Keep the full sample's error rather than drop the replica, which would
      // bias the interval towards well-behaved resamples.
      const bool one_run = std::all_of(draw.begin(), draw.end(), [&](double x) { return x == draw.front(); });
      if (!one_run) {
        curve.err[i] = e.err;
      } else {
        curve.err[i] = full_err[i];
        ++out.degenerate;
      }
    }
    offsets.push_back(fit_offset_power(curve, exponent).a);
  }

  const Estimate spread = mean_with_stderr(offsets);
  out.mean = spread.value;
  out.sd = replicas > 1 ? spread.err * std::sqrt(static_cast<double>(replicas)) : 0.0;
  std::sort(offsets.begin(), offsets.end());
  out.lo68 = quantile(offsets, 0.158655);
  out.hi68 = quantile(offsets, 0.841345);
  out.lo95 = quantile(offsets, 0.025);
  out.hi95 = quantile(offsets, 0.975);
  return out;
}

}  // namespace wetgran::analysis
