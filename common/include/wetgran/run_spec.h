// RunSpec: the immutable definition of one simulation run (what to simulate), kept apart from the
// running state. It round-trips through canonical JSON; its hash identifies a run for deduplication.
// Units: see units.h.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "wetgran/field_range.h"
#include "wetgran/validation_error.h"

namespace wetgran {

// Engine version: part of a run's identity. Bump when results change for the same inputs.
inline constexpr const char* kEngineVersion = "0.2.0";

enum class Integrator { Gear5, Verlet };

struct RunSpec {
  // Every field's default, range, unit and meaning is in the run-parameter table
  // (parameters/run_parameters.cpp); the constructor sets the defaults from there (for the required state
  // point phi, eps, shear_rate: the table's example values).
  RunSpec();

  double phi{}, eps{}, shear_rate{}, L{};
  std::uint64_t seed{};
  double strain{}, strain_skip{};  // strain = shear_rate t; times in tau when shear_rate = 0
  int snapshots{};
  double C{}, alpha{};
  double dt{};  // 0 means "auto" (JSON: "auto")
  double dt_factor{};
  Integrator integrator = Integrator::Gear5;
  double skin{}, velocity_noise{};
  double max_overlap{}, energy_tol{};  // stability guards
  bool profiles{}, window{}, frame{};

  // Throws ValidationError naming the first bad field: the per-field ranges, then what the engine can
  // compute from the fields together (run_limits.h).
  void validate() const;
  std::string integrator_name() const { return integrator == Integrator::Gear5 ? "gear5" : "verlet"; }
};

// Parse from JSON (unknown keys rejected; the required state point phi, eps, shear_rate must be given; other
// missing keys take the defaults; -0 read as 0); validates. Throws ValidationError.
RunSpec run_spec_from_json(const nlohmann::json& j);
// Every field, defaults filled in (the `params` echo). dt is "auto" or a number; a zero prints as 0, never -0,
// so that the same physics has one canonical text and hash.
nlohmann::json to_json(const RunSpec& s);
// Canonical text: sorted keys, fixed number formatting, plus the engine version.
std::string canonical_string(const RunSpec& s);
// Stable 64-bit FNV-1a hash of canonical_string, as 16 hex digits (identity, not security).
std::string spec_hash(const RunSpec& s);

}  // namespace wetgran
