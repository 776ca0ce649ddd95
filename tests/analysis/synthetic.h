// Result-JSON-shaped objects and digests for the analysis tests, built here from the layout of
// common/src/run/run_result.cpp, so the tests do not borrow the code under test to make their inputs.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "wetgran/analysis.h"

namespace synth {

using Profile = std::array<double, 10>;

struct Sigma {
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

// v_y = shear_rate (x - L/2) at the stripe centres x_k = (k + 1/2) L/10.
inline Profile ideal_profile(double shear_rate, double L) {
  Profile p{};
  for (int k = 0; k < 10; ++k) p[static_cast<std::size_t>(k)] = shear_rate * ((k + 0.5) * L / 10 - L / 2);
  return p;
}

// A shear band as in the paper's Fig. 3: two plugs of almost constant velocity, the shear in between.
inline Profile banded_profile(double shear_rate, double L) {
  Profile p{};
  for (int k = 0; k < 10; ++k) p[static_cast<std::size_t>(k)] = (k < 5 ? -1 : 1) * shear_rate * L / 2 * 0.8;
  return p;
}

inline nlohmann::json stress_json(const Sigma& s) { return {{"xx", s.xx}, {"xy", s.xy}, {"yx", s.yx}, {"yy", s.yy}}; }

// One snapshot; the window part (when given) has its own profile and stress.
inline nlohmann::json snapshot(double strain, const Profile& v_y, const Sigma& s, bool with_window = false,
                               const Profile& window_v_y = {}, const Sigma& window_s = {}, long window_steps = 100) {
  nlohmann::json j;
  j["strain"] = strain;
  j["time"] = strain;
  j["stress"] = stress_json(s);
  j["stress"]["kinetic"] = stress_json({});
  j["stress"]["contact"] = stress_json(s);
  j["stripes"] = {{"v_y", v_y},
                  {"density", Profile{}},
                  {"density_small", Profile{}},
                  {"density_large", Profile{}},
                  {"temperature", Profile{}}};
  j["bridges"] = 100;
  j["ruptures"] = 10;
  j["energy"] = {{"kinetic", 0.0},    {"elastic", 0.0},    {"capillary", 0.0}, {"total", 0.0},
                 {"work_shear", 0.0}, {"dissipated", 0.0}, {"residual", 0.0}};
  if (with_window) j["window"] = {{"stress", stress_json(window_s)}, {"v_y", window_v_y}, {"steps", window_steps}};
  return j;
}

struct RunParams {
  double phi = 0.78, eps = 0.05, shear_rate = 0.1, L = 20;
  std::uint64_t seed = 1;
  double cpu_seconds = 10, nu_measured = 1.9;
  int N = 194;
  std::string status = "ok";
  // params.snapshots: the run's protocol option (its set of options, option_sets.h); -1: as many as given.
  int snapshots_asked = -1;
};

inline nlohmann::json result(const RunParams& p, const std::vector<nlohmann::json>& snapshots) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["engine_version"] = "test";
  j["status"] = p.status;
  if (p.status != "ok") j["error"] = "step 12 (t = 0.1): overlap beyond 0.25 R_s";
  j["params"] = {{"phi", p.phi},   {"eps", p.eps},   {"shear_rate", p.shear_rate}, {"L", p.L},
                 {"seed", p.seed}, {"strain", 10.0}, {"strain_skip", 4.0},         {"snapshots", p.snapshots_asked < 0 ? static_cast<int>(snapshots.size()) : p.snapshots_asked}};
  j["N"] = p.N;
  j["N_small"] = p.N / 2;
  j["N_large"] = p.N / 2;
  j["n_a"] = p.N / (p.L * p.L);
  j["phi_actual"] = p.N / (p.L * p.L) * 0.8072;
  j["dt"] = 0.01;
  j["steps"] = 1000;
  j["cpu_seconds"] = p.cpu_seconds;
  j["wall_seconds"] = p.cpu_seconds;
  j["snapshots"] = snapshots;
  j["summary"] = {{"stress_mean", stress_json({})},
                  {"nu_measured", p.nu_measured},
                  {"ruptures", 100},
                  {"energy_balance_residual", 0.01}};
  return j;
}

// Sample mean and standard error of the mean, written out here so the tests do not check the code
// against itself.
inline double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

inline double stderr_of(const std::vector<double>& x) {
  const double m = mean(x), n = static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / (n - 1) / n);
}

// A digest as digest_run would give it, for the statistical tests that need thousands of runs.
inline wetgran::analysis::RunDigest digest(const RunParams& p, const Sigma& mean, int accepted = 10, int rejected = 0) {
  wetgran::analysis::RunDigest d;
  d.id = "phi" + std::to_string(p.phi) + "-gd" + std::to_string(p.shear_rate) + "-s" + std::to_string(p.seed);
  d.status = p.status;
  d.phi = p.phi;
  d.eps = p.eps;
  d.L = p.L;
  d.shear_rate = p.shear_rate;
  d.seed = p.seed;
  d.N = p.N;
  d.n_a = p.N / (p.L * p.L);
  d.phi_actual = d.n_a * 0.8072;
  d.cpu_seconds = p.cpu_seconds;
  d.accepted = accepted;
  d.rejected = rejected;
  d.mean_xx = mean.xx;
  d.mean_xy = mean.xy;
  d.mean_yx = mean.yx;
  d.mean_yy = mean.yy;
  d.nu_measured = p.nu_measured;
  return d;
}

// A flow curve a + b gd^2 per component, with Gaussian run-to-run noise of standard deviation `noise`.
struct FlowLaw {
  Sigma a{0.095, 0.09, 0.09, 0.097}, b{27, 6, 6, 27};
  Sigma at(double gd) const {
    return {a.xx + b.xx * gd * gd, a.xy + b.xy * gd * gd, a.yx + b.yx * gd * gd, a.yy + b.yy * gd * gd};
  }
};

inline std::vector<wetgran::analysis::RunDigest> noisy_digests(const FlowLaw& law, const std::vector<double>& rates,
                                                               int seeds, double noise, std::mt19937_64& rng,
                                                               double phi = 0.78) {
  std::normal_distribution<double> g(0.0, noise);
  std::vector<wetgran::analysis::RunDigest> out;
  for (double gd : rates)
    for (int s = 1; s <= seeds; ++s) {
      Sigma m = law.at(gd);
      m.xx += g(rng);
      m.xy += g(rng);
      m.yx += g(rng);
      m.yy += g(rng);
      RunParams p;
      p.phi = phi;
      p.shear_rate = gd;
      p.seed = static_cast<std::uint64_t>(s);
      out.push_back(digest(p, m));
    }
  return out;
}

}  // namespace synth
