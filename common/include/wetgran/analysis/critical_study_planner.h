// The planner of a critical-force study (docs/analysis.md, Critical-force studies): from the runs a study has
// (one decreasing ramp, then runs that hold a force F for a hold length H), the bracket [lo, hi] of F_c at the
// current hold, whether the study is finished (and why), and otherwise the next runs: held runs at new forces,
// more seeds at the bracket's ends, or extensions of held runs to a longer hold (bit-identical continuations,
// docs/engine.md, Extending a run). Pure code: no store, no server. Units: wetgran/units.h (force per disk
// F_c, time tau, CPU time s).
//
// A held run ramps from a force above the bracket down to F over a short ramp, then holds F for H; its
// verdict at H is the engine's arrest rule at its end (docs/engine.md, Arrest criterion). A trajectory (a
// force and a seed) may have several runs, each extending the one before to a longer hold. Its verdict at a
// hold h:
//   - a finished run of hold h: that run's verdict;
//   - else a finished longer run: arrested at h when that run arrested at a hold time t with
//     t + arrest_window <= h (the same trajectory, so what it did by h is known), flowing otherwise;
//   - else a shorter run that arrested: arrested (a packing jammed under a constant force is taken to stay
//     jammed); a shorter run still flowing: unknown until it is extended.
// A force's verdict at h is known when every trajectory at it is; it is arrested when more than half of them
// are. The bracket at h: hi the lowest flowing force, lo the highest arrested force below hi.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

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

// One held run of a trajectory.
struct CriticalHeldRun {
  std::string id;
  double force = 0;        // the held force (F_c)
  std::uint64_t seed = 0;
  double hold = 0;         // tau the force is held (the run's time less its ramp)
  bool finished = false;   // done or failed; false: queued or running
  bool ok = false;         // done with a readable cosine result
  std::string error;       // why not ok
  bool arrested = false;
  double arrest_time = std::numeric_limits<double>::quiet_NaN();  // since the hold began (tau), when arrested
  double cpu_seconds = 0;  // the trajectory's CPU up to this run's end (an extension's includes its parent's)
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

// The verdict of a trajectory at a hold.
enum class HoldVerdict { Unknown, Arrested, Flowing };

struct CriticalEstimate {
  bool defined = false;      // a bracket exists at the current hold
  std::string note;          // why not
  double lo = 0, hi = 0;     // F_c
  double rel_width = 0;      // (hi - lo) / ((hi + lo) / 2)
  double F_c = 0;            // (lo + hi) / 2
  double half_width = 0;     // (hi - lo) / 2
  // Each seed's own value: the midpoint of its own bracket over the forces it ran at, or, when all its runs
  // arrested (flowed), its highest arrested (lowest flowing) force, a bound.
  double seed_scatter = 0;   // sample standard deviation of the seeds' own values (0 with fewer than 2)
  int seeds_used = 0;        // seeds with a value
  double F_c_err = 0;        // sqrt(half_width^2 + seed_scatter^2 / seeds_used)
  double hold = 0;           // the hold the bracket is read at (tau)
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

// {defined, note} or {defined, lo, hi, rel_width, F_c, F_c_err, half_width, seed_scatter, seeds_used, hold};
// numbers that are not finite are null.
nlohmann::json to_json(const CriticalEstimate& e);
// {action, force, seed, hold, parent, expected_cpu, reason} (force and seed not for the ramp; parent for an
// extension).
nlohmann::json to_json(const CriticalAction& a);

// The study's first run: the range ramp from force_start down to 0.
CriticalAction range_ramp_action(double force_start, std::uint64_t seed, double expected_cpu);

// The verdict of the trajectory (force, seed) at hold h from its runs (the rules above).
HoldVerdict hold_verdict(const std::vector<CriticalHeldRun>& held, double force, std::uint64_t seed, double h,
                         double arrest_window);

// The next step. While runs are in flight the plan waits (Running, no actions) with the estimate so far.
// Throws std::invalid_argument for a non-positive target, hold_time, force_max, or seeds < 1.
CriticalPlan plan_critical_study(const CriticalPlanInput& input);

}  // namespace wetgran::analysis
