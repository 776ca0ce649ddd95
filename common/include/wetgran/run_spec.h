// RunSpec: the immutable definition of one simulation run (what to simulate), kept apart from the
// running state. It round-trips through canonical JSON; its hash identifies a run for deduplication.
// Units: see units.h.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace wetgran {

// Engine version: part of a run's identity. Bump when results change for the same inputs.
inline constexpr const char* kEngineVersion = "0.2.0";

// A field that is missing, malformed or out of range. `field` is the JSON name; `allowed` names the range.
class ValidationError : public std::runtime_error {
 public:
  ValidationError(std::string field, std::string message, std::string allowed);
  const std::string& field() const { return field_; }
  const std::string& allowed() const { return allowed_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, allowed_, detail_;
};

enum class Integrator { Gear5, Verlet };

// The allowed range of a numeric field, either end open or closed. text() is how errors print it.
struct FieldRange {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;  // false for NaN and infinities
  std::string text() const;       // e.g. "[0.05, 0.9]", "(0, 1e6]"
};

// How ranges and limits print numbers: %.<digits>g without the exponent's plus sign and leading zeros,
// as the docs write them ("1e6", "2.5e-3").
std::string format_number(double v, int digits = 6);

// The per-field ranges (the ones that depend on another field, strain_skip < strain, are in validate()).
namespace field_range {
inline constexpr FieldRange phi{0.05, 0.90};
inline constexpr FieldRange eps{0.0, 1.0};
inline constexpr FieldRange shear_rate{0.0, 10.0};
inline constexpr FieldRange L{5.0, 2000.0};
inline constexpr FieldRange strain{0.0, 1e6, true};
inline constexpr FieldRange snapshots{1, 100000};
inline constexpr FieldRange C{0.0, 1e12, true};
inline constexpr FieldRange alpha{0.25, 4.0};
inline constexpr FieldRange dt{0.0, 1.0, true};  // when explicit; its top is kMaxTimeStep (run_limits.h)
inline constexpr FieldRange dt_factor{0.0, 100.0, true};
inline constexpr FieldRange skin{0.01, 2.0};
inline constexpr FieldRange velocity_noise{0.0, 10.0};
inline constexpr FieldRange max_overlap{0.0, 1.0, true};
inline constexpr FieldRange energy_tol{0.0, 1e6, true};
}  // namespace field_range

struct RunSpec {
  // --- identity of the physical point ---
  double phi = 0.78;         // target packing fraction (0.05 .. 0.90)
  double eps = 0.05;         // capillary energy F_c s_c in F_c D; s_c = eps. 0 = dry (no bridges)
  double shear_rate = 0.02;  // 1/tau; 0 = unsheared box (then strain and strain_skip are times in tau)
  double L = 20.0;           // box side in D
  std::uint64_t seed = 1;    // everything random derives from it
  // --- protocol (paper §III.B) ---
  double strain = 10.0;       // total strain shear_rate * t
  double strain_skip = 4.0;   // measurement starts here
  int snapshots = 150;        // evenly spaced in strain over [strain_skip, strain], both ends included
  // --- force laws ---
  double C = 1e4;             // hardness: F_r = C sqrt(R_i R_j/(R_i+R_j)) delta^alpha
  double alpha = 1.5;         // repulsion exponent (Hertz = 3/2)
  // --- numerics ---
  double dt = 0.0;            // time step in tau; 0 means "auto" (JSON: "auto")
  double dt_factor = 1.0;     // multiplies the automatic dt (work-precision studies); ignored with explicit dt
  Integrator integrator = Integrator::Gear5;
  double skin = 0.3;          // neighbour-list skin in D
  double velocity_noise = 0.01;  // std of the initial random velocities about the ideal profile, D/tau
  // --- stability guards ---
  double max_overlap = 0.25;  // fail when an overlap exceeds this fraction of R_s
  double energy_tol = 0.05;   // fail when |energy-ledger residual| / energy scale exceeds this (see engine docs)
  // --- what to compute and keep ---
  bool profiles = true;       // 10-stripe profiles in snapshots
  bool window = true;         // window averages of stress and v_y between snapshots
  bool frame = true;          // keep the final configuration (positions, bridges, forces)

  // Throws ValidationError naming the first bad field: the per-field ranges, then what the engine can
  // compute from the fields together (run_limits.h).
  void validate() const;
  std::string integrator_name() const { return integrator == Integrator::Gear5 ? "gear5" : "verlet"; }
};

// Parse from JSON (unknown keys rejected; missing keys take defaults; -0 read as 0); validates. Throws
// ValidationError.
RunSpec run_spec_from_json(const nlohmann::json& j);
// Every field, defaults filled in (the `params` echo). dt is "auto" or a number; a zero prints as 0, never -0,
// so that the same physics has one canonical text and hash.
nlohmann::json to_json(const RunSpec& s);
// Canonical text: sorted keys, fixed number formatting, plus the engine version.
std::string canonical_string(const RunSpec& s);
// Stable 64-bit FNV-1a hash of canonical_string, as 16 hex digits (identity, not security).
std::string spec_hash(const RunSpec& s);

}  // namespace wetgran
