#include "wetgran/analysis/aggregate.h"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "analysis/text.h"

namespace wetgran::analysis {

Estimate mean_with_stderr(std::span<const double> samples) {
  Estimate e;
  e.n = static_cast<int>(samples.size());
  if (e.n == 0) return e;
  double sum = 0;
  for (double x : samples) sum += x;
  e.value = sum / e.n;
  if (e.n < 2) return e;
  double ss = 0;  // two-pass: the samples are O(100) values, accuracy beats a streaming formula here
  for (double x : samples) ss += (x - e.value) * (x - e.value);
  e.err = std::sqrt(ss / (e.n - 1) / e.n);
  return e;
}

double student_t_factor(int n) {
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return boost::math::quantile(boost::math::students_t(n - 1), 0.5 + kOneSigmaCoverage / 2);
}

Estimate mean_with_t_stderr(std::span<const double> samples) {
  Estimate e = mean_with_stderr(samples);
  if (e.has_err()) e.err *= student_t_factor(e.n);
  return e;
}

bool same_value(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

bool PointKey::matches(double phi_, double eps_, double L_) const {
  return same_value(phi, phi_) && same_value(eps, eps_) && same_value(L, L_);
}

std::string PointKey::text() const {
  using text::number;
  return "phi = " + number(phi) + ", eps = " + number(eps) + ", L = " + number(L);
}

namespace {

// Fills the estimates of a rate point from its ok and used runs.
void estimate(RatePoint& p) {
  std::vector<double> x;
  x.reserve(p.ok.size());
  for (Component c : kComponents) {
    x.clear();
    for (const RunDigest* d : p.used) x.push_back(d->stress_mean(c));
    p.stress[static_cast<int>(c)] = mean_with_stderr(x);
  }
  x.clear();
  for (const RunDigest* d : p.ok) x.push_back(d->rejected_fraction());
  p.band_probability = mean_with_stderr(x);
  x.clear();
  for (const RunDigest* d : p.ok) x.push_back(d->nu_measured);
  p.nu_measured = mean_with_stderr(x);
}

}  // namespace

std::vector<RatePoint> aggregate_by_shear_rate(std::span<const RunDigest> runs) {
  std::vector<const RunDigest*> sorted;
  sorted.reserve(runs.size());
  for (const auto& d : runs) sorted.push_back(&d);
  // Seed order inside a rate is what "the first k seeds" of the error-against-CPU study means.
  std::stable_sort(sorted.begin(), sorted.end(), [](const RunDigest* a, const RunDigest* b) {
    return std::tie(a->shear_rate, a->seed, a->id) < std::tie(b->shear_rate, b->seed, b->id);
  });

  std::vector<RatePoint> points;
  for (const RunDigest* d : sorted) {
    if (points.empty() || !same_value(points.back().shear_rate, d->shear_rate)) {
      points.emplace_back();
      points.back().shear_rate = d->shear_rate;
    }
    RatePoint& p = points.back();
    if (!d->ok()) {
      ++p.failed;
      continue;
    }
    p.ok.push_back(d);
    p.accepted += d->accepted;
    p.rejected += d->rejected;
    if (d->accepted > 0) p.used.push_back(d);
  }
  for (auto& p : points) estimate(p);
  return points;
}

Estimate band_probability(std::span<const RatePoint> rates) {
  Estimate e;
  double sum = 0, var = 0;
  int k = 0;
  bool every_rate_has_err = true;
  for (const auto& p : rates) {
    if (!(p.shear_rate > 0) || p.ok.empty()) continue;
    ++k;
    e.n += static_cast<int>(p.ok.size());
    sum += p.band_probability.value;
    every_rate_has_err = every_rate_has_err && p.band_probability.has_err();
    if (p.band_probability.has_err()) var += p.band_probability.err * p.band_probability.err;
  }
  if (k == 0) return e;
  e.value = sum / k;
  if (every_rate_has_err) e.err = std::sqrt(var) / k;
  return e;
}

std::optional<std::string> uneven_sampling_warning(std::span<const RatePoint> rates) {
  const RatePoint *most = nullptr, *fewest = nullptr;
  for (const auto& p : rates) {
    if (!(p.shear_rate > 0) || p.ok.empty()) continue;
    if (!most || p.ok.size() > most->ok.size()) most = &p;
    if (!fewest || p.ok.size() < fewest->ok.size()) fewest = &p;
  }
  if (!most || most->ok.size() <= kUnevenSamplingRatio * fewest->ok.size()) return std::nullopt;
  const auto rate = [](const RatePoint* p) {
    std::ostringstream s;
    s << p->ok.size() << " runs at shear rate " << p->shear_rate;
    return s.str();
  };
  return "the shear rates are unevenly sampled (" + rate(most) + ", " + rate(fewest) +
         "): the shear-band probability weights each rate equally, so its error is mostly that of the sparse "
         "rates; compare the per-rate values";
}

}  // namespace wetgran::analysis
