#include "wetgran/analysis/error_vs_cpu.h"

#include <algorithm>
#include <cmath>

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/flow_curve_fit.h"

namespace wetgran::analysis {

std::optional<double> cpu_seconds_for_relative_error(double coefficient, double sigma_a, double relative) {
  if (!(coefficient > 0) || !(sigma_a > 0) || !(relative > 0)) return std::nullopt;
  const double target = relative * sigma_a;
  return (coefficient / target) * (coefficient / target);
}

namespace {

// digamma(x) for x > 0: recurrence up to x >= 6, then the asymptotic series (|error| < 1e-10).
double digamma(double x) {
  double shift = 0;
  for (; x < 6; x += 1) shift -= 1 / x;
  const double f = 1 / (x * x);
  return shift + std::log(x) - 0.5 / x - f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f / 240)));
}

// E[log s] - log sigma for a standard deviation estimated with nu degrees of freedom (s^2 ~ sigma^2
// chi2_nu / nu): (digamma(nu/2) - log(nu/2)) / 2, about -1/(2 nu). At nu = 1 it is -0.64.
double log_stderr_bias(double nu) { return 0.5 * (digamma(nu / 2) - std::log(nu / 2)); }

// The fit on the first k runs at every rate; empty when a rate has fewer than 2 values among them.
std::optional<ErrorVsCpuPoint> fit_subset(const std::vector<double>& shear_rate,
                                          const std::vector<std::vector<CostedRun>>& runs, int k, double exponent) {
  ErrorVsCpuPoint point;
  point.runs_per_rate = k;
  FlowCurve curve;
  std::vector<int> n;
  std::vector<double> values;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    values.clear();
    const auto take = std::min(runs[i].size(), static_cast<std::size_t>(k));
    for (std::size_t j = 0; j < take; ++j) {
      point.cpu_seconds += runs[i][j].cpu_seconds;
      ++point.runs;
      if (runs[i][j].has_value) values.push_back(runs[i][j].value);
    }
    const Estimate e = mean_with_stderr(values);
    if (!(e.err > 0)) return std::nullopt;
    n.push_back(e.n);
    curve.shear_rate.push_back(shear_rate[i]);
    curve.value.push_back(e.value);
    curve.err.push_back(e.err);
  }
  const LinearFit fit = fit_offset_power(curve, exponent);
  point.sigma_a = fit.a;
  point.sigma_a_err = fit.a_err();
  // a = sum_i c_i y_i with c_i = (var_a + cov_ab x_i^p) / err_i^2, so var_a = sum_i v_i, v_i = c_i^2 err_i^2:
  // a sum of variance estimates with n_i - 1 dof each, whose effective dof is Welch-Satterthwaite's.
  double denominator = 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const double c = (fit.var_a + fit.cov_ab * std::pow(curve.shear_rate[i], exponent)) / (curve.err[i] * curve.err[i]);
    const double v = c * c * curve.err[i] * curve.err[i];
    denominator += v * v / (n[i] - 1);
  }
  point.effective_dof = denominator > 0 ? fit.var_a * fit.var_a / denominator : 0;
  return point;
}

}  // namespace

ErrorVsCpu error_vs_cpu(const std::vector<double>& shear_rate, const std::vector<std::vector<CostedRun>>& runs,
                        double sigma_a, double exponent) {
  ErrorVsCpu out;
  std::size_t most = 0;
  for (const auto& r : runs) {
    most = std::max(most, r.size());
    for (const auto& run : r) out.cpu_seconds_spent += run.cpu_seconds;
  }
  if (shear_rate.size() >= 2) {
    for (int k = 2; k <= static_cast<int>(most); ++k)
      if (auto p = fit_subset(shear_rate, runs, k, exponent)) out.points.push_back(*p);
  }

  // log err = log c - (1/2) log t, so log c is a weighted mean of log(err sqrt(t)). Each subset's log err
  // is corrected for the low bias of a standard error from few runs and weighted by its effective dof
  // (Var log s ~ 1/(2 nu)); otherwise the 2-run subsets, whose errors come out too small, would pull c down.
  double sum = 0, sum_w = 0;
  for (const auto& p : out.points) {
    if (p.cpu_seconds > 0 && p.sigma_a_err > 0 && p.effective_dof > 0) {
      sum += p.effective_dof *
             (std::log(p.sigma_a_err) - log_stderr_bias(p.effective_dof) + 0.5 * std::log(p.cpu_seconds));
      sum_w += p.effective_dof;
    }
  }
  if (sum_w == 0) {
    out.note = out.points.empty() ? "no subset of runs could be fitted" : "no CPU time recorded for the runs";
    return out;
  }
  out.coefficient = std::exp(sum / sum_w);
  out.cpu_seconds_to_5pct = cpu_seconds_for_relative_error(*out.coefficient, sigma_a, 0.05);
  out.cpu_seconds_to_1pct = cpu_seconds_for_relative_error(*out.coefficient, sigma_a, 0.01);
  if (!out.cpu_seconds_to_5pct) out.note = "sigma_a is not positive: a relative error is not defined";
  return out;
}

}  // namespace wetgran::analysis
