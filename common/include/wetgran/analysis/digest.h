// RunDigest: one run reduced for the analysis under one FilterOptions — a few numbers instead of the
// full result JSON, so the daemon digests once at ingest and fits from digests at query time.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "wetgran/analysis/filter.h"
#include "wetgran/support/document.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

// The four reported stress components (units.h: sigma_xy = -Pi_xy > 0 in steady shear).
enum class Component { xx, xy, yx, yy };
inline constexpr Component kComponents[] = {Component::xx, Component::xy, Component::yx, Component::yy};
const char* to_string(Component c);

struct RunDigest {
  std::string id;                                  // run id (daemon) or file name (wgsim fit)
  std::string status = "ok";                       // the result's status; only "ok" digests enter fits
  std::string error;                               // the result's reason, when not ok
  double phi = 0, eps = 0, L = 0, shear_rate = 0;  // params echo (target phi, F_c D, D, 1/tau)
  std::uint64_t seed = 0;
  int N = 0;
  double n_a = 0, phi_actual = 0, cpu_seconds = 0;            // n_a in 1/D^2; cpu_seconds of the whole run (s)
  int accepted = 0, rejected = 0;                             // snapshots
  double mean_xx = 0, mean_xy = 0, mean_yx = 0, mean_yy = 0;  // over accepted snapshots (valid if accepted > 0), F_c/D
  double nu_measured = 0;  // summary.nu_measured: ruptures per disk per unit strain over the measured window
  // The engine options besides phi, eps, L, shear rate and seed that change the physics (strain,
  // strain_skip, snapshots, C, alpha, integrator, dt, dt_factor, velocity_noise), as canonical JSON;
  // empty when unknown (digests stored before it existed). Fits warn when a point mixes protocols.
  std::string protocol;
  FilterOptions filter;    // the options this digest was made with; fits check they match
  // The result's engine_version; empty when unknown (digests stored before it was recorded).
  std::string engine_version;

  bool ok() const { return status == "ok"; }
  int snapshots() const { return accepted + rejected; }
  double rejected_fraction() const;  // rejected / snapshots (0 when there are none)
  double stress_mean(Component c) const;
};

// Reads a wgsim result (common/src/run/run_result.cpp). A result whose status is not "ok" gives a digest
// with that status and no snapshot statistics. Snapshots whose window holds no step (window.steps = 0)
// are skipped in window mode (neither accepted nor rejected). Throws wetgran::ValidationError naming
// the JSON path of a missing or malformed field (e.g. "snapshots[3].stripes.v_y"), or when the profiles
// the filter needs were not recorded.
RunDigest digest_run(const nlohmann::json& result, const FilterOptions& opt, std::string id);

// The filter's verdict on one snapshot of a result, as digest_run counts it.
struct SnapshotVerdict {
  double strain = 0;     // the snapshot's strain
  bool judged = false;   // false: window mode and the window holds no step (neither accepted nor rejected)
  std::array<double, units::kStripes> v_y{};         // the profile judged (D/tau); valid if judged
  std::array<double, units::kStripes> deviation{};   // stripe_deviations of v_y; valid if judged
  double max_deviation = 0;                          // profile_deviation of v_y; valid if judged
  bool accepted = false;                             // max_deviation <= threshold
};

// The verdicts on every snapshot of a result, in order, under the options; digest_run's accepted and
// rejected counts are the judged verdicts' counts. Reads params.shear_rate, params.L and the snapshots
// whatever the result's status. Throws wetgran::ValidationError as digest_run does.
std::vector<SnapshotVerdict> snapshot_verdicts(const nlohmann::json& result, const FilterOptions& opt);

// Digests cannot be re-filtered: throws std::invalid_argument naming the first digest made with other
// options than `opt` (`caller` starts the message).
void require_filter(const std::vector<RunDigest>& runs, const FilterOptions& opt, const char* caller);

// The digest's table (wetgran/support/document.h): every field once, with its unit and meaning.
const document::Table<RunDigest>& document_table(document::Tag<RunDigest>);

nlohmann::json to_json(const RunDigest& d);
// Inverse of to_json(RunDigest); throws wetgran::ValidationError on a malformed digest.
RunDigest digest_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
