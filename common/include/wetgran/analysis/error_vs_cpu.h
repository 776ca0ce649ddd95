// Error against run time (docs/analysis.md, Error against CPU time): what the next digit of sigma_a costs.
//
// The fit is repeated on growing subsets of runs — the first k seeds at every shear rate, k = 2, 3, ... —
// and the standard error of sigma_a is recorded against the CPU seconds those runs took (including runs
// without accepted snapshots: they cost time too). Runs are independent samples, so err = c / sqrt(t) is
// expected; c is fitted with the exponent fixed at -1/2, in log space. The error of a subset is itself an
// estimate from few runs: its log is biased low (by -0.64 for one degree of freedom) and scattered
// (variance ~ 1/(2 nu)). Each subset's log error is therefore corrected by that bias and weighted by nu,
// the Welch-Satterthwaite effective degrees of freedom of sigma_a_err.
// The projection t = (c / (target * sigma_a))^2 is the total CPU time for a relative error `target`.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wetgran::analysis {

// One run as seen by the cost model: its value (the run's mean, when it had accepted snapshots) and cost.
struct CostedRun {
  bool has_value = false;
  double value = 0;        // F_c/D
  double cpu_seconds = 0;  // s
};

struct ErrorVsCpuPoint {
  int runs_per_rate = 0;                // k
  int runs = 0;                         // runs in the subset (all rates)
  double effective_dof = 0;             // Welch-Satterthwaite degrees of freedom of sigma_a_err
  double cpu_seconds = 0;               // their total CPU time (s)
  double sigma_a = 0, sigma_a_err = 0;  // F_c/D
};

struct ErrorVsCpu {
  std::vector<ErrorVsCpuPoint> points;
  double cpu_seconds_spent = 0;               // all runs given (s)
  std::optional<double> coefficient;          // c in err = c / sqrt(t), F_c/D s^(1/2)
  std::optional<double> cpu_seconds_to_5pct;  // total CPU time for sigma_a_err = 0.05 |sigma_a| (s)
  std::optional<double> cpu_seconds_to_1pct;
  std::string note;  // why a number is missing, when one is
};

// runs[i]: the runs at shear_rate[i] in seed order. sigma_a: the full fit's offset (relative targets
// are taken against it). A subset is fitted only when every rate has 2 or more runs with values in it.
ErrorVsCpu error_vs_cpu(const std::vector<double>& shear_rate, const std::vector<std::vector<CostedRun>>& runs,
                        double sigma_a, double exponent = 2.0);

// Total CPU time for err = relative * |sigma_a| under err = c / sqrt(t); empty unless c > 0, sigma_a > 0.
std::optional<double> cpu_seconds_for_relative_error(double coefficient, double sigma_a, double relative);

}  // namespace wetgran::analysis
