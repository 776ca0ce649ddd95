#include "engine/flow_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wetgran::engine {

std::vector<double> fine_velocity_profile(const Particles& p, double L, int stripes) {
  std::vector<double> mv(stripes, 0.0), m(stripes, 0.0);
  const double scale = stripes / L;
  for (int i = 0; i < p.size(); ++i) {
    const int k = std::clamp(static_cast<int>(p.x[i] * scale), 0, stripes - 1);
    mv[k] += p.mass[i] * p.vy[i];
    m[k] += p.mass[i];
  }
  for (int k = 0; k < stripes; ++k) mv[k] = m[k] > 0 ? mv[k] / m[k] : std::numeric_limits<double>::quiet_NaN();
  return mv;
}

RunResult::Summary::FlowShape flow_shape(const std::vector<Snapshot>& snapshots, double L, double V_mean,
                                         double rupture_rate, int N) {
  RunResult::Summary::FlowShape f;
  if (snapshots.empty() || snapshots.front().fine_v_y.empty()) return f;
  const int n = static_cast<int>(snapshots.front().fine_v_y.size());
  f.stripes = n;
  f.profile.assign(n, 0.0);
  for (const auto& s : snapshots) {
    if (static_cast<int>(s.fine_v_y.size()) != n ||
        std::any_of(s.fine_v_y.begin(), s.fine_v_y.end(), [](double v) { return std::isnan(v); }))
      continue;
    for (int k = 0; k < n; ++k) f.profile[k] += s.fine_v_y[k];
    ++f.snapshots;
  }
  if (f.snapshots == 0) {
    f.profile.clear();
    return f;
  }
  for (double& v : f.profile) v /= f.snapshots;
  double mean = 0;
  for (double v : f.profile) mean += v / n;
  double variance = 0, a = 0, b = 0, jumps = 0;
  for (int k = 0; k < n; ++k) {
    const double phase = 2 * std::numbers::pi * (k + 0.5) / n;
    const double d = f.profile[k] - mean;
    variance += d * d;
    a += 2.0 / n * d * std::cos(phase);
    b += 2.0 / n * d * std::sin(phase);
    jumps += std::abs(f.profile[(k + 1) % n] - f.profile[k]);
  }
  if (variance > 0) f.first_mode_fraction = 0.5 * n * (a * a + b * b) / variance;
  f.mean_abs_gradient = jumps / L;
  f.mean_abs_gradient_cosine = 4 * std::abs(V_mean) / L;
  if (jumps > 0 && N > 0) f.nu_flow_gradient = rupture_rate / (N * *f.mean_abs_gradient);
  return f;
}

}  // namespace wetgran::engine
