// The planner of a critical-force study (docs/analysis.md, Critical-force studies): from the runs a study has
// (one decreasing ramp, then runs that hold a force F for a hold length H), the bracket [lo, hi] of F_c at the
// current hold, whether the study is finished (and why), and otherwise the next runs: held runs at new forces,
// more seeds at the bracket's ends, or extensions of held runs to a longer hold (bit-identical continuations,
// docs/engine.md, Extending a run). Pure code: no store, no server. Units: wetgran/units.h (force per disk
// F_c, time tau, CPU time s).
//
// A held run ramps from a force above the bracket down to F over a short ramp, then holds F for H; its
// verdict at H is the engine's arrest rule at its end (docs/engine.md, Arrest criterion). A trajectory (a
// force and a seed) may have several runs, each extending the one before to a longer hold. The verdicts and
// the bracket at a hold follow held_bracket.h, the rule every critical-force answer reads F_c by.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wetgran/analysis/held_bracket.h"

namespace wetgran::analysis {

// The starting bracket is [F_ramp, kCriticalUpperFactor F_ramp] (capped at the held runs' force_start), F_ramp
// the arrest force of the range ramp.
inline constexpr double kCriticalUpperFactor = 3.0;
// A bracket without an arrested (flowing) end grows by this factor down (up) per step.
inline constexpr double kCriticalExpandFactor = 2.0;
// Forces below kCriticalForceFloor * force_max are not tried: F_c is out of the study's reach.
inline constexpr double kCriticalForceFloor = 1e-3;

// The range ramp: force_start down to 0 over its whole run.
struct CriticalRamp {
  std::string id;
  bool finished = false;  // done or failed
  bool ok = false;        // done with a readable cosine result
  std::string error;      // why not ok
  bool arrested = false;
  double arrest_time = std::numeric_limits<double>::quiet_NaN();   // tau
  double arrest_force = std::numeric_limits<double>::quiet_NaN();  // F_c
  double cpu_seconds = 0;
};

struct CriticalPlanInput {
  std::optional<CriticalRamp> ramp;  // nullopt: not submitted yet
  std::vector<CriticalHeldRun> held;
  double target_rel_width = 0.1;     // (hi - lo) / ((hi + lo) / 2) to reach
  int seeds = 3;                     // trajectories at each end of the final bracket
  std::uint64_t first_seed = 1;
  double hold_time = 0;              // the first hold T (tau); later holds are 2T, 4T, ...
  double hold_max = 0;               // no hold longer than this (tau)
  double hold_ramp_time = 0;         // each held run's ramp (tau)
  double arrest_window = 0;          // tau
  double force_max = 0;              // held forces stay at or below this (F_c): the held runs' force_start
  double budget_left = 0;            // CPU seconds the study may still spend
  double ramp_cpu = 0;               // expected CPU of the range ramp (s)
  double cpu_per_tau = 0;            // expected CPU per tau of a held run before one has finished (s / tau)
};

enum class CriticalActionKind { Ramp, Hold, Extend };
const char* to_string(CriticalActionKind k);  // "ramp", "hold", "extend"

struct CriticalAction {
  CriticalActionKind kind = CriticalActionKind::Hold;
  double force = 0;          // held force (not for the ramp)
  std::uint64_t seed = 0;
  double hold = 0;           // the run's hold (tau)
  std::string parent;        // Extend: the run it continues
  double expected_cpu = 0;   // s
  std::string reason;
};

// How a critical-force study stands after a plan (Met: the bracket is as narrow as the target and its hold has
// converged); the server's study state (server/src/studies/study_state.h) names each.
enum class CriticalVerdict { Running, Met, BudgetSpent, OutOfReach };

struct CriticalPlan {
  CriticalEstimate estimate;
  CriticalVerdict verdict = CriticalVerdict::Running;
  std::string reason;
  std::vector<CriticalAction> actions;  // when running with none in flight: the next batch
};

// {action, force, seed, hold, parent, expected_cpu, reason} (force and seed not for the ramp; parent for an
// extension).
nlohmann::json to_json(const CriticalAction& a);

// The study's first run: the range ramp from force_start down to 0.
CriticalAction range_ramp_action(double force_start, std::uint64_t seed, double expected_cpu);

// The next step. While runs are in flight the plan waits (Running, no actions) with the estimate so far.
// Throws std::invalid_argument for a non-positive target, hold_time, force_max, or seeds < 1.
CriticalPlan plan_critical_study(const CriticalPlanInput& input);

}  // namespace wetgran::analysis
