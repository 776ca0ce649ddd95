// Cosine-protocol result JSON for the analysis tests, built here from the contract's layout of a cosine
// result (docs/result-format.md: params echo with protocol "cosine", snapshots with time, force, V and
// energy.work_field, a summary with V_mean, nu_flow, rupture_rate and arrest), so the tests do not borrow
// the code under test to make their inputs.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace synth {

struct CosineRun {
  double phi = 0.78, eps = 0.05, L = 18;
  std::uint64_t seed = 1;
  double force_amplitude = 0.05;       // F at t >= ramp_time (F_c)
  std::optional<double> force_start;   // F at t = 0 of a ramp; empty: "none"
  double ramp_time = 0, time = 1000, time_skip = 200, arrest_window = 20;  // tau
  std::string status = "ok";
  int N = 256;
  double cpu_seconds = 20;
  double V_mean = 0.02, rupture_rate = 3.0;
  std::optional<double> nu_flow = 1.7;  // empty: null (V_mean = 0)
  bool arrested = false;
  double arrest_time = 0, arrest_force = 0;
};

// F(t) of the contract: force_start + (force_amplitude - force_start) min(t / ramp_time, 1), or the amplitude.
inline double force_at(const CosineRun& r, double t) {
  if (r.ramp_time == 0) return r.force_amplitude;
  const double s = t < r.ramp_time ? t / r.ramp_time : 1.0;
  return *r.force_start + (r.force_amplitude - *r.force_start) * s;
}

// A decreasing ramp from `start` to `end` over ramp_time that arrests when the force has fallen to
// `arrest_force` (arrest_force in (end, start]).
inline CosineRun ramp_run(std::uint64_t seed, double start, double end, double ramp_time, double arrest_force) {
  CosineRun r;
  r.seed = seed;
  r.force_start = start;
  r.force_amplitude = end;
  r.ramp_time = ramp_time;
  r.time = ramp_time;  // the ramp spans the run
  r.arrested = true;
  r.arrest_time = (start - arrest_force) / (start - end) * ramp_time;
  r.arrest_force = arrest_force;
  r.V_mean = 0.001;
  return r;
}

inline nlohmann::json cosine_snapshot(const CosineRun& r, double t) {
  const nlohmann::json sigma = {{"xx", 0.5}, {"xy", 0.0}, {"yx", 0.0}, {"yy", 0.5}};
  nlohmann::json s;
  s["time"] = t;
  s["force"] = force_at(r, t);
  s["V"] = r.V_mean;
  s["stress"] = sigma;
  s["stripes"] = {{"v_y", std::vector<double>(10, 0.0)}, {"density", std::vector<double>(10, 0.8)}};
  s["bridges"] = 300;
  s["ruptures"] = 40;
  s["energy"] = {{"kinetic", 0.1}, {"elastic", 0.01}, {"capillary", -30.0}, {"total", -29.89},
                 {"work_field", 5.0}, {"dissipated", 4.9}, {"residual", 0.0}};
  s["window"] = {{"stress", sigma}, {"v_y", std::vector<double>(10, 0.0)}, {"V", r.V_mean}, {"steps", 100}};
  return s;
}

inline nlohmann::json cosine_result(const CosineRun& r) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["engine_version"] = "test";
  j["status"] = r.status;
  if (r.status != "ok") j["error"] = "step 12 (t = 0.1): overlap beyond 0.25 R_s";
  j["params"] = {{"protocol", "cosine"},
                 {"phi", r.phi},
                 {"eps", r.eps},
                 {"L", r.L},
                 {"seed", r.seed},
                 {"force_amplitude", r.force_amplitude},
                 {"force_start", r.force_start ? nlohmann::json(*r.force_start) : nlohmann::json("none")},
                 {"ramp_time", r.ramp_time},
                 {"time", r.time},
                 {"time_skip", r.time_skip},
                 {"arrest_window", r.arrest_window},
                 {"snapshots", 2}};
  j["N"] = r.N;
  j["N_small"] = r.N / 2;
  j["N_large"] = r.N / 2;
  j["n_a"] = r.N / (r.L * r.L);
  j["phi_actual"] = r.N / (r.L * r.L) * 0.8072;
  j["dt"] = 0.01;
  j["steps"] = 100000;
  j["cpu_seconds"] = r.cpu_seconds;
  j["wall_seconds"] = r.cpu_seconds;
  j["snapshots"] = {cosine_snapshot(r, r.time_skip), cosine_snapshot(r, r.time)};
  if (r.status != "ok") return j;
  j["summary"] = {{"stress_mean", {{"xx", 0.5}, {"xy", 0.0}, {"yx", 0.0}, {"yy", 0.5}}},
                  {"window_stress_mean", {{"xx", 0.5}, {"xy", 0.0}, {"yx", 0.0}, {"yy", 0.5}}},
                  {"ruptures", 2400},
                  {"rupture_rate", r.rupture_rate},
                  {"V_mean", r.V_mean},
                  {"nu_flow", r.nu_flow ? nlohmann::json(*r.nu_flow) : nlohmann::json(nullptr)},
                  {"bridges_mean", 300.0},
                  {"energy_balance_residual", 0.01},
                  {"energy_error_max", 1e-4},
                  {"arrest",
                   {{"arrested", r.arrested},
                    {"time", r.arrested ? nlohmann::json(r.arrest_time) : nlohmann::json(nullptr)},
                    {"force", r.arrested ? nlohmann::json(r.arrest_force) : nlohmann::json(nullptr)}}}};
  return j;
}

}  // namespace synth
