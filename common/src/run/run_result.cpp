#include "wetgran/run/run_result.h"

#include <nlohmann/json.hpp>

namespace wetgran {
namespace {

nlohmann::json stress_json(const Stress& s) { return {{"xx", s.xx}, {"xy", s.xy}, {"yx", s.yx}, {"yy", s.yy}}; }

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json event_json(const char* happened, const RunResult::Summary::StressEvent& e) {
  return {{happened, e.happened}, {"time", optional_json(e.time)}, {"stress", optional_json(e.stress)}};
}

// A snapshot of a shear run, of a cosine run (force and V, the field's work, no strain), or of a stress run
// (the shear rate and the imposed stress beside the strain).
nlohmann::json snapshot_json(const Snapshot& s, Protocol protocol) {
  const bool cosine = protocol == Protocol::Cosine;
  nlohmann::json j;
  if (cosine) {
    j["force"] = s.force;
    j["V"] = s.V;
  } else {
    j["strain"] = s.strain;
  }
  if (protocol == Protocol::Stress) {
    j["shear_rate"] = s.shear_rate;
    j["stress_target"] = s.stress_target;
  }
  j["time"] = s.time;
  j["stress"] = stress_json(s.stress);
  j["stress"]["kinetic"] = stress_json(s.kinetic);
  j["stress"]["contact"] = stress_json(s.contact);
  j["stress"]["capillary"] = stress_json(s.capillary);
  if (s.has_profiles) {
    j["stripes"] = {{"v_y", s.v_y},
                    {"density", s.density},
                    {"density_small", s.density_small},
                    {"density_large", s.density_large},
                    {"temperature", s.temperature}};
  }
  if (!s.fine_v_y.empty()) j["fine_stripes"] = {{"v_y", s.fine_v_y}};  // NaN is written as null
  j["bridges"] = s.bridges;
  j["ruptures"] = s.ruptures;
  j["energy"] = {{"kinetic", s.energy.kinetic},         {"elastic", s.energy.elastic},
                 {"capillary", s.energy.capillary},     {"total", s.energy.total},
                 {cosine ? "work_field" : "work_shear", s.energy.work},
                 {"dissipated", s.energy.dissipated},   {"residual", s.energy.residual}};
  if (s.has_window) {
    j["window"] = {{"stress", stress_json(s.window_stress)}, {"v_y", s.window_v_y}, {"steps", s.window_steps}};
    if (cosine) j["window"]["V"] = s.window_V;
  }
  return j;
}

}  // namespace

nlohmann::json to_json(const Frame& f) {
  nlohmann::json j;
  j["L"] = f.L;
  j["offset"] = f.offset;
  j["x"] = f.x;
  j["y"] = f.y;
  j["r"] = f.r;
  j["bridges"] = f.bridges;
  auto forces = nlohmann::json::array();
  for (const auto& c : f.forces) forces.push_back({c.i, c.j, c.f});
  j["forces"] = std::move(forces);
  return j;
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Ok: return "ok";
    case RunStatus::Failed: return "failed";
    case RunStatus::Cancelled: return "cancelled";
  }
  return "failed";
}

std::optional<RunStatus> run_status_from_string(std::string_view s) {
  for (RunStatus v : {RunStatus::Ok, RunStatus::Failed, RunStatus::Cancelled})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

nlohmann::json to_json(const RunResult& r) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["engine_version"] = kEngineVersion;
  j["status"] = to_string(r.status);
  if (!r.error.empty()) j["error"] = r.error;
  j["params"] = to_json(r.params);
  j["N"] = r.N;
  j["N_small"] = r.N_small;
  j["N_large"] = r.N_large;
  j["phi_actual"] = r.phi_actual;
  j["n_a"] = r.n_a;
  j["dt"] = r.dt;
  j["steps"] = r.steps;
  j["neighbor_rebuilds"] = r.neighbor_rebuilds;
  j["cpu_seconds"] = r.cpu_seconds;
  j["wall_seconds"] = r.wall_seconds;
  if (!r.resumed_at_steps.empty()) j["resumed_at_steps"] = r.resumed_at_steps;
  auto snaps = nlohmann::json::array();
  for (const auto& s : r.snapshots) snaps.push_back(snapshot_json(s, r.params.protocol));
  j["snapshots"] = std::move(snaps);
  const auto& m = r.summary;
  j["summary"] = {{"stress_mean", stress_json(m.stress_mean)},
                  {"window_stress_mean", stress_json(m.window_stress_mean)},
                  {"ruptures", m.ruptures},
                  {"bridges_mean", m.bridges_mean},
                  {"energy_error_max", m.energy_error_max},
                  {"energy_balance_residual", optional_json(m.energy_balance_residual)}};
  if (r.params.protocol == Protocol::Cosine) {
    j["summary"]["rupture_rate"] = m.rupture_rate;
    j["summary"]["V_mean"] = m.V_mean;
    j["summary"]["nu_flow"] = optional_json(m.nu_flow);
    j["summary"]["arrest"] = {{"arrested", m.arrest.arrested},
                              {"time", optional_json(m.arrest.time)},
                              {"force", optional_json(m.arrest.force)}};
    if (m.flow_shape) {
      const auto& f = *m.flow_shape;
      j["summary"]["flow_shape"] = {{"stripes", f.stripes},
                                    {"snapshots", f.snapshots},
                                    {"profile", f.profile},
                                    {"first_mode_fraction", optional_json(f.first_mode_fraction)},
                                    {"mean_abs_gradient", optional_json(f.mean_abs_gradient)},
                                    {"mean_abs_gradient_cosine", optional_json(f.mean_abs_gradient_cosine)},
                                    {"nu_flow_gradient", optional_json(f.nu_flow_gradient)}};
    }
  } else if (r.params.protocol == Protocol::Stress) {
    j["summary"]["shear_rate_mean"] = m.shear_rate_mean;
    j["summary"]["strain"] = m.strain;
    j["summary"]["arrest"] = event_json("arrested", m.stress_arrest);
    j["summary"]["startup"] = event_json("started", m.startup);
  } else {
    j["summary"]["nu_measured"] = m.nu_measured;
  }
  if (r.frame) j["frame"] = to_json(*r.frame);
  return j;
}

}  // namespace wetgran
