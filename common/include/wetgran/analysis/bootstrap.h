// Bootstrap over runs for the arrest stress: a second interval for sigma_a that does not rest on the
// Gaussian error propagation of the weighted fit (outlier runs, skewed run-to-run scatter).
#pragma once

#include <cstdint>
#include <vector>

namespace wetgran::analysis {

struct BootstrapInterval {
  int replicas = 0;
  std::uint64_t seed = 0;
  double mean = 0, sd = 0;    // of the replica offsets (F_c/D)
  double lo68 = 0, hi68 = 0;  // percentile interval 15.87 % .. 84.13 %
  double lo95 = 0, hi95 = 0;  // percentile interval 2.5 % .. 97.5 %
  int degenerate = 0;         // resampled points whose runs were all one run (zero spread); they keep
                              // the full sample's standard error as weight
};

// samples[i] holds the per-run means at shear_rate[i]. Each replica redraws, independently at every
// rate, as many runs as there are (with replacement), recomputes the points and their standard errors
// and refits a + b shear_rate^exponent. Deterministic for a given seed on one build (std::mt19937_64).
// Throws std::invalid_argument when replicas < 1 or a rate has fewer than 2 runs.
BootstrapInterval bootstrap_offset(const std::vector<double>& shear_rate,
                                   const std::vector<std::vector<double>>& samples, int replicas, std::uint64_t seed,
                                   double exponent = 2.0);

}  // namespace wetgran::analysis
