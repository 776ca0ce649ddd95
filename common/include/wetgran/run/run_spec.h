// RunSpec: the immutable definition of one simulation run (what to simulate), kept apart from the
// running state. It round-trips through canonical JSON; its hash identifies a run for deduplication.
// Units: see units.h.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "wetgran/field_range.h"
#include "wetgran/support/enum_names.h"
#include "wetgran/validation_error.h"

namespace wetgran {

// Engine version: part of a run's identity. Bump when results change for the same inputs.
inline constexpr const char* kEngineVersion = "0.4.0";

enum class Integrator { Gear5, Verlet };

// How the flow is driven (docs/engine.md, Protocols): "shear", Lees-Edwards boundaries at a shear rate;
// "cosine", a fully periodic box in which every disk feels the force F(t) cos(2 pi x / L) along y
// (cosine_force.h); "stress", Lees-Edwards boundaries whose shear rate responds to an imposed shear stress
// (stress_target.h, docs/engine.md, Protocols).
enum class Protocol { Shear, Cosine, Stress };
inline constexpr auto kProtocolNames = enum_names<Protocol>(
    "protocol", {{Protocol::Shear, "shear"}, {Protocol::Cosine, "cosine"}, {Protocol::Stress, "stress"}});
inline const char* to_string(Protocol p) { return kProtocolNames.to_string(p); }
// The protocol a name (as to_string writes it) stands for; throws UnknownName for any other text.
inline Protocol protocol_from_string(std::string_view name) { return kProtocolNames.parse(name); }
// Whether the protocol's run length and skip are times in tau (parameters time, time_skip; shear_rate 0 in
// the spec): cosine and stress. A shear run's are strains.
inline bool timed_protocol(Protocol p) { return p != Protocol::Shear; }
// The name of the run-length parameter: "time" of a timed protocol, else "strain".
inline const char* run_length_name(Protocol p) { return timed_protocol(p) ? "time" : "strain"; }

struct RunSpec {
  // Every field's default, range, unit and meaning is in the run-parameter table
  // (parameters/run_parameters.cpp); the constructor sets the defaults from there (for the required state
  // point phi, eps, shear_rate: the table's example values).
  RunSpec();

  Protocol protocol = Protocol::Shear;
  double phi{}, eps{}, shear_rate{}, L{};  // shear_rate is 0 in a cosine run
  std::uint64_t seed{};
  // The run length and where measuring starts: strains shear_rate t of a shear run (parameters strain,
  // strain_skip), times in tau when shear_rate = 0, which a cosine run's parameters time, time_skip set.
  double strain{}, strain_skip{};
  int snapshots{};
  double C{}, alpha{};
  double dt{};  // 0 means "auto" (JSON: "auto")
  double dt_factor{};
  Integrator integrator = Integrator::Gear5;
  double skin{}, velocity_noise{};
  int threads{};  // threads of the run; changes the last bits of results, not their statistics
  double max_overlap{}, energy_tol{};  // stability guards
  bool profiles{}, window{}, frame{};
  int fine_stripes{};  // stripes of the fine v_y profile in every snapshot (0: none); records only
  // Cosine protocol (cosine_force.h): the force amplitude F at t >= ramp_time (F_c per disk), the ramp's
  // start F(0) (negative: no ramp), the ramp's length in tau (0: a fixed force), and the time without flow
  // that marks the arrest of the flow (tau).
  double force_amplitude{}, force_start{}, ramp_time{}, arrest_window{};
  // Stress protocol (stress_target.h, docs/engine.md, Protocols): the imposed shear stress sigma_xy at
  // t >= ramp_time (parameter stress, F_c/D), the ramp's start (negative: no ramp; ramp_time above), and the
  // inertia m (F_c tau^2 / D) and damping eta (F_c tau / D) of the feedback law (engine/stress_control.h).
  double stress_target{}, stress_start{}, stress_inertia{}, stress_damping{};

  // Throws ValidationError naming the first bad field: the per-field ranges, then what the engine can
  // compute from the fields together (run_limits.h).
  void validate() const;
  std::string integrator_name() const { return integrator == Integrator::Gear5 ? "gear5" : "verlet"; }
};

// Parse from JSON (unknown keys rejected, and keys of the other protocol; the required parameters of the
// protocol must be given: phi, eps and shear_rate or force_amplitude; other missing keys take the defaults; -0
// read as 0; a `preset` is first replaced by the values it sets, parameters/protocol_presets.h); validates.
// Throws ValidationError.
RunSpec run_spec_from_json(const nlohmann::json& request);
// Every parameter of the run's protocol, defaults filled in (the `params` echo). dt is "auto" or a number; a zero prints as 0, never -0,
// so that the same physics has one canonical text and hash.
nlohmann::json to_json(const RunSpec& s);
// Canonical text: sorted keys, fixed number formatting, plus the engine version.
std::string canonical_string(const RunSpec& s);
// Stable 64-bit FNV-1a hash of canonical_string, as 16 hex digits (identity, not security).
std::string spec_hash(const RunSpec& s);

}  // namespace wetgran
