#include "wetgran/parameters/run_parameters.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "wetgran/run/run_limits.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/units.h"
#include "engine/arrest_watch.h"

// The tables name only the fields a row sets (designated initializers); the others keep their defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace wetgran {
namespace {

using nlohmann::json;

template <class T>
RunParameter field(T RunSpec::*member, Parameter info) {
  return {std::move(info), [member](const RunSpec& s) { return json(s.*member == T{} ? T{} : s.*member); },
          [member](RunSpec& s, const json& v) { s.*member = v.get<T>(); }};
}

// A distance of the arrest rule as the meaning text writes it ("1", "0.5").
std::string distance_text(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", d);
  return buf;
}

std::vector<RunParameter> make_parameter_table() {
  using T = ParameterType;
  std::vector<RunParameter> t;
  // --- how the flow is driven ---
  t.push_back({{.name = "protocol", .type = T::Choice, .default_value = "shear", .words = kProtocolNames.names(),
                .meaning = "shear: Lees-Edwards boundaries at shear_rate; cosine: a periodic box driven by the force "
                           "F cos(2 pi x/L) along y on every disk; stress: Lees-Edwards boundaries whose shear rate "
                           "follows the imposed shear stress (docs/engine.md, Protocols)"},
               [](const RunSpec& s) { return json(to_string(s.protocol)); },
               [](RunSpec& s, const json& v) {
                 s.protocol = protocol_from_string(v.get<std::string>());
               }});
  // --- the state point ---
  t.push_back(field(&RunSpec::phi, {.name = "phi", .example = 0.78, .range = {0.05, 0.90},
                                    .meaning = "target packing fraction; N = 2 round(phi L^2 / 2a), a the mean disk area (units.h)"}));
  t.push_back(field(&RunSpec::eps, {.name = "eps", .example = 0.05, .range = {0.0, 1.0}, .unit = units::kEnergyUnit,
                                    .meaning = "capillary energy eps = F_c s_c (so the rupture gap s_c = eps); 0: dry, no bridges"}));
  t.push_back(field(&RunSpec::shear_rate,
                    {.name = "shear_rate", .example = 0.02, .range = {0.0, 10.0}, .unit = units::kShearRateUnit,
                     .meaning = "Lees-Edwards shear rate; 0: an unsheared box (the strains are then times in tau)",
                     .protocol = "shear"}));
  t.push_back(field(&RunSpec::L, {.name = "L", .default_value = 20.0, .range = {5.0, 2000.0},
                                  .unit = units::kLengthUnit, .meaning = "side of the square periodic box"}));
  t.push_back(field(&RunSpec::seed, {.name = "seed", .type = T::Integer, .default_value = 1,
                                     .range = {0.0, 9007199254740992.0}, .allowed_note = "integer [0, 2^53]",
                                     .meaning = "random seed: everything random (placement, velocities) derives from it"}));
  // --- the cosine drive (cosine_force.h) ---
  t.push_back(field(&RunSpec::force_amplitude,
                    {.name = "force_amplitude", .example = 0.01, .range = {0.0, 100.0}, .unit = "F_c",
                     .meaning = "force amplitude F per disk (F(t) after the ramp, or throughout without one)",
                     .protocol = "cosine"}));
  t.push_back({{.name = "force_start", .default_value = "none", .range = {0.0, 100.0}, .words = {"none"},
                .unit = "F_c", .meaning = "F at t = 0 of a linear ramp to force_amplitude over ramp_time; none: no ramp",
                .protocol = "cosine"},
               [](const RunSpec& s) { return s.force_start < 0 ? json("none") : json(s.force_start); },
               [](RunSpec& s, const json& v) { s.force_start = v.is_string() ? -1.0 : v.get<double>(); }});
  // --- the stress drive (stress_target.h, engine/stress_control.h) ---
  t.push_back(field(&RunSpec::stress_target,
                    {.name = "stress", .example = 0.1, .range = {0.0, 100.0}, .unit = units::kStressUnit,
                     .meaning = "imposed shear stress sigma_xy (sign of units.h; after the ramp, or throughout "
                                "without one)",
                     .protocol = "stress"}));
  t.push_back({{.name = "stress_start", .default_value = "none", .range = {0.0, 100.0}, .words = {"none"},
                .unit = units::kStressUnit,
                .meaning = "imposed stress at t = 0 of a linear ramp to stress over ramp_time; none: no ramp",
                .protocol = "stress"},
               [](const RunSpec& s) { return s.stress_start < 0 ? json("none") : json(s.stress_start); },
               [](RunSpec& s, const json& v) { s.stress_start = v.is_string() ? -1.0 : v.get<double>(); }});
  t.push_back(field(&RunSpec::stress_inertia,
                    {.name = "stress_inertia", .default_value = 10.0, .range = {0.0, 1e6, true},
                     .unit = "F_c tau^2/D",
                     .meaning = "inertia m of the feedback law shear_rate = I + e/eta, m dI/dt = e, e = stress - "
                                "sigma_xy (docs/engine.md, Protocols)",
                     .protocol = "stress"}));
  t.push_back(field(&RunSpec::stress_damping,
                    {.name = "stress_damping", .default_value = 5.0, .range = {0.0, 1e12, true},
                     .unit = "F_c tau/D",
                     .meaning = "damping eta of the feedback law (see stress_inertia); large: the pure inertia law",
                     .protocol = "stress"}));
  t.push_back(field(&RunSpec::ramp_time,
                    {.name = "ramp_time", .default_value = 0.0, .range = {0.0, 1e7}, .unit = units::kTimeUnit,
                     .meaning = "length of the ramp from force_start (cosine) or stress_start (stress); 0: no ramp",
                     .protocol = "cosine stress"}));
  t.push_back(field(&RunSpec::arrest_window,
                    {.name = "arrest_window", .default_value = 20.0, .range = {0.0, 1e6, true},
                     .unit = units::kTimeUnit,
                     .meaning = "the flow is sustained while its cosine mode (stress: the Lees-Edwards boundary) "
                                "moves at least " +
                                distance_text(engine::kFlowDistance) +
                                " D per arrest_window, and has arrested when it was not for the last arrest_window "
                                "of the run (docs/engine.md)",
                     .protocol = "cosine stress"}));
  // --- run length ---
  t.push_back(field(&RunSpec::strain, {.name = "strain", .default_value = 10.0, .range = {0.0, 1e6, true},
                                       .meaning = "total strain shear_rate t at the end of the run",
                                       .protocol = "shear"}));
  t.push_back(field(&RunSpec::strain_skip,
                    {.name = "strain_skip", .default_value = 4.0, .range = {0.0, 1e6, false, true},
                     .allowed_note = "[0, strain)", .meaning = "strain at which measuring (the first snapshot) starts",
                     .protocol = "shear"}));
  // The cosine run's length binds to the same RunSpec fields: with shear_rate 0 they are times (run_spec.h).
  t.push_back(field(&RunSpec::strain, {.name = "time", .default_value = 1000.0, .range = {0.0, 1e6, true},
                                       .unit = units::kTimeUnit, .meaning = "length of the run",
                                       .protocol = "cosine stress"}));
  t.push_back(field(&RunSpec::strain_skip,
                    {.name = "time_skip", .default_value = 200.0, .range = {0.0, 1e6, false, true},
                     .allowed_note = "[0, time)", .unit = units::kTimeUnit,
                     .meaning = "time at which measuring (the first snapshot) starts",
                     .protocol = "cosine stress"}));
  t.push_back(field(&RunSpec::snapshots,
                    {.name = "snapshots", .type = T::Integer, .default_value = 150, .range = {1, 100000},
                     .meaning = "snapshots evenly spaced in strain (cosine: in time) from where measuring starts to the end, both included"}));
  // --- force laws ---
  t.push_back(field(&RunSpec::C, {.name = "C", .default_value = 1e4, .range = {0.0, 1e12, true},
                                  .unit = "F_c D^-(alpha+1/2)",
                                  .meaning = "repulsion hardness: F_r = C sqrt(R_i R_j/(R_i+R_j)) delta^alpha"}));
  t.push_back(field(&RunSpec::alpha, {.name = "alpha", .default_value = 1.5, .range = {0.25, 4.0},
                                      .meaning = "repulsion exponent (Hertz: 3/2)"}));
  // --- numerics ---
  t.push_back({{.name = "dt", .default_value = "auto", .range = {0.0, kMaxTimeStep, true}, .words = {"auto"},
                .unit = units::kTimeUnit, .meaning = "time step; auto: from the collision time (docs/engine.md)"},
               [](const RunSpec& s) { return s.dt == 0.0 ? json("auto") : json(s.dt); },
               [](RunSpec& s, const json& v) { s.dt = v.is_string() ? 0.0 : v.get<double>(); }});
  t.push_back(field(&RunSpec::dt_factor, {.name = "dt_factor", .default_value = 1.0, .range = {0.0, 100.0, true},
                                          .meaning = "multiplies the automatic dt (work-precision studies); ignored with an explicit dt"}));
  t.push_back({{.name = "integrator", .type = T::Choice, .default_value = "gear5", .words = {"gear5", "verlet"},
                .meaning = "6-value Gear predictor-corrector (5th order) or velocity Verlet"},
               [](const RunSpec& s) { return json(s.integrator_name()); },
               [](RunSpec& s, const json& v) {
                 s.integrator = v.get<std::string>() == "verlet" ? Integrator::Verlet : Integrator::Gear5;
               }});
  t.push_back(field(&RunSpec::skin, {.name = "skin", .default_value = 0.3, .range = {0.01, 2.0},
                                     .unit = units::kLengthUnit, .meaning = "neighbour-list skin (affects speed only)"}));
  t.push_back(field(&RunSpec::threads,
                    {.name = "threads", .type = T::Integer, .default_value = 1, .range = {1, 64},
                     .meaning = "threads of the run, over blocks of 256 disks (at most one per block); the same "
                                "count gives the same bits, other counts the same statistics (docs/engine.md, "
                                "Threads); a run takes that many worker slots"}));
  t.push_back(field(&RunSpec::velocity_noise,
                    {.name = "velocity_noise", .default_value = 0.01, .range = {0.0, 10.0}, .unit = "D/tau",
                     .meaning = "standard deviation of the initial random velocities about the ideal profile"}));
  // --- stability guards ---
  t.push_back(field(&RunSpec::max_overlap, {.name = "max_overlap", .default_value = 0.25, .range = {0.0, 1.0, true},
                                            .unit = "R_s", .meaning = "stability guard: the run fails when an overlap exceeds this"}));
  t.push_back(field(&RunSpec::energy_tol,
                    {.name = "energy_tol", .default_value = 0.05, .range = {0.0, 1e6, true},
                     .meaning = "stability guard: the run fails when the relative energy-ledger error exceeds this (docs/engine.md)"}));
  // --- what to compute and keep ---
  t.push_back(field(&RunSpec::profiles, {.name = "profiles", .type = T::Boolean, .default_value = true,
                                         .meaning = "10-stripe profiles in every snapshot"}));
  t.push_back(field(&RunSpec::window, {.name = "window", .type = T::Boolean, .default_value = true,
                                       .meaning = "window averages of stress and v_y between snapshots"}));
  t.push_back(field(&RunSpec::frame, {.name = "frame", .type = T::Boolean, .default_value = true,
                                      .meaning = "keep the final configuration (positions, bridges, forces; GET /v1/runs/{id}/frame)"}));
  t.push_back(field(&RunSpec::fine_stripes,
                    {.name = "fine_stripes", .type = T::Integer, .default_value = 0, .range = {0, 2000},
                     .allowed_note = "integer [0, L] (stripes at least 1 D wide)",
                     .meaning = "stripes of a fine v_y profile in every snapshot, and the flow's shape in a cosine "
                                "run's summary (summary.flow_shape); 0: none",
                     .omit_at_default = true}));
  return t;
}

}  // namespace

const std::vector<RunParameter>& run_parameter_table() {
  static const std::vector<RunParameter> table = make_parameter_table();
  return table;
}

const std::vector<Parameter>& run_parameters() {
  static const std::vector<Parameter> infos = [] {
    std::vector<Parameter> v;
    for (const auto& r : run_parameter_table()) v.push_back(r.info);
    return v;
  }();
  return infos;
}

bool is_protocol_option(const Parameter& parameter) {
  for (const char* name : {"protocol", "phi", "eps", "L", "shear_rate", "seed", "threads"})
    if (parameter.name == name) return false;
  return true;
}

bool belongs_to(const Parameter& parameter, Protocol p) {
  if (parameter.protocol.empty()) return true;
  const std::string name = to_string(p);
  // A space-separated list of protocol names.
  for (std::size_t at = 0; at <= parameter.protocol.size();) {
    const std::size_t end = std::min(parameter.protocol.find(' ', at), parameter.protocol.size());
    if (parameter.protocol.compare(at, end - at, name) == 0) return true;
    at = end + 1;
  }
  return false;
}

const Parameter& run_parameter(const std::string& name) {
  if (const Parameter* p = find_parameter(run_parameters(), name)) return *p;
  throw std::logic_error("no run parameter '" + name + "'");
}

}  // namespace wetgran
