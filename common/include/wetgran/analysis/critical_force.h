// CriticalForce: the critical force of the cosine protocol at one (phi, eps, L) as a value (wgsim fit
// --critical, GET /v1/critical-forces), described field by field in docs/analysis.md; critical_force
// computes it from the CosineDigests of the point; to_json and critical_force_from_json write and read the
// document through its tables (document_table below). F_c is the sustained reading (sustained_force: runs held at a fixed force after a flowing
// start) where held runs bracket it, else the ramp reading (the slowest decreasing ramp) as a quick
// estimate; `reading` says which. The rules are in critical_force.cpp and docs/analysis.md. Units: forces
// per disk in the force unit (the capillary force, units.h; written F_cap on screen), ramp rates in that
// unit per tau, velocities in D/tau, nu in ruptures per disk per unit strain. A number that is not defined
// is NaN here, null in JSON.
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/arrest_fit.h"
#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/analysis/fit.h"
#include "wetgran/analysis/held_bracket.h"
#include "wetgran/analysis/theory.h"
#include "wetgran/support/document.h"
#include "wetgran/support/enum_names.h"

namespace wetgran::analysis {

inline constexpr int kCriticalForceSchemaVersion = 4;

// CriticalForce::reading: where F_c comes from. Only sustained points enter the fit of B.
enum class Reading {
  Sustained,  // the bracket of the held runs
  Ramp,       // the slowest decreasing ramp (no bracket)
  None,       // neither: F_c is null
};
inline constexpr auto kReadingNames = enum_names<Reading>(
    "reading", {{Reading::Sustained, "sustained"}, {Reading::Ramp, "ramp"}, {Reading::None, "none"}});
inline const char* to_string(Reading r) { return kReadingNames.to_string(r); }
inline constexpr char kCriticalForceKind[] = "critical_force";

// The decreasing-ramp runs of one ramp rate (ramps[]).
struct RampEntry {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double rate = 0;                    // (force_start - force_amplitude) / ramp_time, per tau
  double F_c = kNaN, F_c_err = kNaN;  // mean of arrest_force over the `arrested` runs, standard error across them
  int runs = 0;                       // ok runs at this rate
  int arrested = 0;                   // arrested after flowing, during the ramp (0 < t_a <= ramp_time): averaged
  int never_flowed = 0;               // arrested at t_a = 0
  int not_arrested = 0;               // still flowing at the end of the run
  int arrested_in_hold = 0;           // arrested after the ramp, in the hold at force_amplitude: not averaged
};

// The fixed-force runs (ramp_time = 0) of one force (fixed_force[]).
struct FixedForceEntry {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // "rest": ramp_time 0, the force from t = 0 on a packing at rest; "ramp": held after a ramp from
  // force_start (a flowing start when force_start > F_c). Kept apart: they differ where the flow is hysteretic.
  std::string start = "rest";
  double force = 0;                         // force_amplitude, F_c
  int runs = 0;                             // ok runs at this force
  int arrested = 0;                         // of them, arrested (at any t_a)
  double V_mean = kNaN, V_mean_err = kNaN;  // mean over the runs of summary.V_mean, standard error (D/tau)
};

// The sustained reading of F_c: the force that keeps a flowing state flowing, bracketed by the runs held at
// a fixed force after a flowing start (CosineDigest::held_after_flowing_start), read by the rule of the
// critical-force studies (held_bracket.h: trajectories by force and seed, a force arrested when most of its
// trajectories are, F_c_err = sqrt(half_width^2 + seed_err^2)) at the longest hold of the runs at which they
// bracket F_c. A run's hold is time - ramp_time; an extended run's longer hold is its trajectory's. At a hold
// shorter than a trajectory's longest run, that run counts as arrested if it arrested by the hold
// (kSustainedArrestWindow: the engine's arrest time already follows its quiet window). NaN where no held
// run gives a side; without a bracket, F_low and F_high are the sides the longest hold gives.
inline constexpr double kSustainedArrestWindow = 0.0;  // tau
struct SustainedForce {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double F_low = kNaN, F_high = kNaN;    // forces per disk
  double nu_low = kNaN, nu_high = kNaN;  // F L / (8 eps), as nu_cosine
  double F_c = kNaN, F_c_err = kNaN;     // (F_low + F_high) / 2 and its error (above)
  double half_width = kNaN;              // (F_high - F_low) / 2
  double hold = kNaN;                    // the hold the bracket is read at (tau)
  int seeds = 0;                         // seeds with a value of their own (held_bracket.h)
  double seed_err = kNaN;                // t-scaled standard error of the seeds' values (seeds >= 2)
  int runs = 0;                          // held runs from a flowing start (ok)
  std::vector<std::string> run_ids;      // their ids

  bool has_F_c() const;
};

// The sustained reading from the cosine runs of one point (those held after a flowing start are used, the
// others ignored; failed runs too). A study calls it on its own runs.
SustainedForce sustained_force(std::span<const CosineDigest> runs);

struct CriticalForceRunCounts {
  int total = 0, ok = 0, failed = 0, ramp = 0, fixed_force = 0, unused = 0;  // unused: neither ramp nor held
};

struct CriticalForce {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::string> units;  // kind of number -> its unit
  double phi = 0, eps = 0, L = 0;
  Reading reading = Reading::None;
  double F_c = kNaN, F_c_err = kNaN;              // sustained.F_c(_err), or F_c_ramp(_err) when reading "ramp"
  double F_c_ramp = kNaN, F_c_ramp_err = kNaN;    // the slowest ramp rate with an arrested run: quick estimate
  double F_c_ramp_rate = kNaN;                    // that rate (per tau)
  double nu_cosine = kNaN, nu_cosine_err = kNaN;  // F_c L / (8 eps)
  double nu_theory = kNaN, nu_theory_err = kNaN;  // theory.h at the target phi; err: B_err propagated
  double nu_shear = kNaN, nu_shear_err = kNaN;    // the shear fit's theory.nu_measured, when given
  double ratio = kNaN, ratio_err = kNaN;          // nu_cosine / nu_shear
  int runs_used = 0;                              // runs of the reading (held runs, or the ramp's arrested runs)
  CriticalForceRunCounts runs;
  std::vector<std::string> run_ids;          // ids of the runs of the reading
  std::vector<RampEntry> ramps;              // by rate, slowest first
  std::vector<FixedForceEntry> fixed_force;  // by force
  SustainedForce sustained;                  // from the runs held after a flowing start
  std::vector<std::string> warnings;

  bool has_F_c() const;
  bool sustained_reading() const { return reading == Reading::Sustained; }
};

// The shear measurement of nu at the same point: the gamma-dot -> 0 extrapolation of the shear fit.
struct ShearNu {
  double value = CriticalForce::kNaN, err = CriticalForce::kNaN;
};
// fit.theory.nu_measured +- nu_measured_err; empty when the fit has no finite nu_measured.
std::optional<ShearNu> shear_nu(const Fit& fit);
// nu_shear of a point from its shear digests: fit_point under `opt`, then shear_nu. Empty without runs, or
// with a line in `warnings` saying why there is none (the runs could not be fitted, no finite nu_measured).
std::optional<ShearNu> shear_nu_of_runs(const std::vector<RunDigest>& runs, const FitOptions& opt,
                                        std::vector<std::string>& warnings);

// Why the document has no F_c ("no held run brackets F_c and no ramp run arrested after flowing"), or empty
// when it has one.
std::optional<std::string> missing_F_c_reason(const CriticalForce& c);

// The units map every critical-force document carries.
std::map<std::string, std::string> critical_force_units();

// The critical force of one (phi, eps, L) from its cosine runs; nu_shear and ratio when `shear` is given.
// Throws std::invalid_argument when `runs` is empty or spans several points.
CriticalForce critical_force(std::span<const CosineDigest> runs, const std::optional<ShearNu>& shear = std::nullopt,
                             const TheoryParams& theory = {});

using CosinePointGroup = PointGroupOf<CosineDigest>;

// The document's tables (wetgran/support/document.h): every field once, with its unit and meaning.
const document::Table<RampEntry>& document_table(document::Tag<RampEntry>);
const document::Table<FixedForceEntry>& document_table(document::Tag<FixedForceEntry>);
const document::Table<SustainedForce>& document_table(document::Tag<SustainedForce>);
const document::Table<CriticalForceRunCounts>& document_table(document::Tag<CriticalForceRunCounts>);
const document::Table<CriticalForce>& document_table(document::Tag<CriticalForce>);

nlohmann::json to_json(const CriticalForce& c);
// Reads a critical-force document; throws wetgran::ValidationError naming the JSON path of a missing or
// malformed field ("ramps[1].F_c_err: must be a number or null").
CriticalForce critical_force_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
