// The bracket of F_c from held runs (docs/analysis.md, The sustained reading): runs that hold a force F for a
// hold length H after a flowing start, grouped into trajectories (a force and a seed; a trajectory's later
// runs extend its earlier ones to longer holds). Both the critical-force studies (critical_study_planner.h)
// and the sustained reading of every critical-force answer (critical_force.h) read F_c through this one rule.
// Units: wetgran/units.h (force per disk F_c, time tau).
//
// A trajectory's verdict at a hold h:
//   - a finished run of hold h: that run's verdict;
//   - else a finished longer run: arrested at h when that run arrested at a hold time t with
//     t + arrest_window <= h (the same trajectory, so what it did by h is known), flowing otherwise;
//   - else a shorter run that arrested: arrested (a packing jammed under a constant force is taken to stay
//     jammed); a shorter run still flowing: unknown until it is extended.
// A force's verdict at h is known when every trajectory at it is; it is arrested when more than half of them
// are (arrest is a stochastic event: a single early arrest among flowing seeds does not move the bracket).
// The bracket at h: hi the lowest known flowing force, lo the highest known arrested force below hi;
// F_c = (lo + hi) / 2 and
//   F_c_err = sqrt(half_width^2 + seed_err^2),  seed_err = t_{n-1} sd(m_s) / sqrt(n)  (n >= 2, else 0),
// m_s each seed's own value: the midpoint of its own bracket over the forces it ran at (its lowest flowing
// force and its highest arrested force below that), or its one bound when it has only one side;
// t_{n-1} the Student-t factor of aggregate.h, so that two or three seeds cannot claim a tiny error.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace wetgran::analysis {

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

// The verdict of a trajectory at a hold.
enum class HoldVerdict { Unknown, Arrested, Flowing };

// The verdict of the trajectory (force, seed) at hold h from its runs (the rules above).
HoldVerdict hold_verdict(const std::vector<CriticalHeldRun>& held, double force, std::uint64_t seed, double h,
                         double arrest_window);

struct HeldTrajectory {
  double force = 0;
  std::uint64_t seed = 0;
  const CriticalHeldRun* newest = nullptr;  // its finished run of the longest hold (null: none yet)
};

// The trajectories at one force and their verdicts at a hold.
struct HeldForce {
  std::vector<HeldTrajectory> trajectories;  // by seed
  int arrested = 0, flowing = 0, unknown = 0;
  bool known() const { return unknown == 0 && !trajectories.empty(); }
  bool arrested_majority() const { return 2 * arrested > arrested + flowing; }
};
using HeldForces = std::map<double, HeldForce>;  // by force, ascending

// Every force of `held` with its trajectories' verdicts at hold h. The runs are kept by pointer: `held`
// must outlive the answer.
HeldForces held_forces_at(const std::vector<CriticalHeldRun>& held, double h, double arrest_window);

struct BracketEnds {
  std::optional<double> lo, hi;  // F_c; nullopt: no such force
};
BracketEnds bracket_ends(const HeldForces& forces);

struct CriticalEstimate {
  bool defined = false;      // a bracket exists at the hold
  std::string note;          // why not
  double lo = 0, hi = 0;     // F_c
  double rel_width = 0;      // (hi - lo) / ((hi + lo) / 2)
  double F_c = 0;            // (lo + hi) / 2
  double half_width = 0;     // (hi - lo) / 2
  double seed_scatter = 0;   // sample standard deviation of the seeds' own values m_s (0 with fewer than 2)
  double seed_err = 0;       // t_{n-1} seed_scatter / sqrt(n) (0 with fewer than 2 seeds)
  int seeds_used = 0;        // seeds with a value
  double F_c_err = 0;        // sqrt(half_width^2 + seed_err^2)
  double hold = 0;           // the hold the bracket is read at (tau)
};

// The bracket and F_c at hold h (the rules above); `forces` is held_forces_at(held, h, arrest_window).
CriticalEstimate held_estimate(const std::vector<CriticalHeldRun>& held, const HeldForces& forces, double h,
                               double arrest_window);

// {defined, note, hold} or {defined, lo, hi, rel_width, F_c, F_c_err, half_width, seed_scatter, seeds_used,
// hold}; numbers that are not finite are null.
nlohmann::json to_json(const CriticalEstimate& e);

}  // namespace wetgran::analysis
