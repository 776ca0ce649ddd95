// A critical-force study's request (POST /v1/studies with "kind": "critical_force", docs/api.md, Studies):
// the point with the cosine protocol's fixed run options, the target width of the bracket of F_c, the seeds
// at the bracket's ends, the range ramp and the held runs' ramp and first hold, the CPU budget. The daemon
// reads the stored request with the same parser. The runs it makes (critical_study_planner.h):
//   - the range ramp: force_start = design.ramp_force_start down to 0 over its whole run (time = ramp_time,
//     time_skip 0), seed first_seed;
//   - a held run at force F and hold H: from design.ramp_force_start down to F over design.hold_ramp_time,
//     then F held for H (time = hold_ramp_time + H, measuring from hold_ramp_time on), with
//     (snapshots - 1) H / hold_time + 1 snapshots, so that its run extended to 2H keeps its spacing and is
//     the run a fresh submit at 2H makes.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "wetgran/field_range.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

// The ranges and defaults of the study's own fields (the run options' are the run-parameter table's).
inline constexpr FieldRange kCriticalWidthRange{0, 1, true, false};  // target.bracket_rel_width
inline constexpr double kCriticalDefaultWidth = 0.1;
inline constexpr int kCriticalSeedsMin = 1, kCriticalSeedsMax = 100;  // design.seeds
inline constexpr int kCriticalDefaultSeeds = 3;
// The range ramp and the held runs' ramp start (F_c), the range ramp's length, the first hold and each held
// run's ramp (tau). Their ranges are the run-parameter table's force_start, ramp_time and time (above 0).
inline constexpr double kCriticalDefaultRampForceStart = 0.2;
inline constexpr double kCriticalDefaultRampTime = 300;
inline constexpr double kCriticalDefaultHoldTime = 100;
inline constexpr double kCriticalDefaultHoldRampTime = 10;

struct CriticalStudyRequest {
  nlohmann::json point;  // the run parameters besides the study's own (protocol, seed, force and time fields)
  double target_rel_width = kCriticalDefaultWidth;
  double budget_cpu_seconds = 0;
  int seeds = kCriticalDefaultSeeds;
  std::uint64_t first_seed = 1;
  double ramp_force_start = kCriticalDefaultRampForceStart;
  double ramp_time = kCriticalDefaultRampTime;
  double hold_time = kCriticalDefaultHoldTime;
  double hold_ramp_time = kCriticalDefaultHoldRampTime;
  double arrest_window = 0;  // the point's (or the table's default), tau
  int snapshots = 0;         // of a held run at hold_time: the point's (or the table's default)
  int priority = 0;
};

// Throws ApiError (400 for a protocol other than cosine, 422 for a bad field) or ValidationError naming the
// field ("point.phi", "design.hold_time", ...).
CriticalStudyRequest critical_study_request_from_json(const nlohmann::json& body);

// The range ramp.
RunSpec critical_ramp_spec(const CriticalStudyRequest& study);
// The held run at `force` and `seed` holding it for `hold` tau.
RunSpec critical_held_spec(const CriticalStudyRequest& study, double force, std::uint64_t seed, double hold);
// The longest hold a held run may have: the run-parameter table's longest time less the held runs' ramp.
double critical_hold_max(const CriticalStudyRequest& study);

}  // namespace wetgran::server
