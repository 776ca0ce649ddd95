// CosineDigest: one run of the cosine protocol reduced for the critical-force analysis
// (docs/analysis.md, Critical force and universality): its parameters, its flow and its arrest, a few
// numbers instead of the full result JSON. Units: wetgran/units.h; forces are per disk in F_c, times in
// tau, velocities in D/tau. A number that is not known is NaN here and null in the JSON.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "wetgran/support/document.h"

namespace wetgran::analysis {

inline constexpr char kCosineProtocol[] = "cosine";

// True when the result's params.protocol is "cosine". A result without params.protocol is a shear result.
bool is_cosine_result(const nlohmann::json& result);

struct CosineDigest {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::string id;                  // run id (daemon) or file name (wgsim fit)
  std::string status = "ok";       // the result's status; only "ok" digests enter the analysis
  std::string error;               // the result's reason, when not ok
  double phi = 0, eps = 0, L = 0;  // params echo (target phi, F_c D, D)
  std::uint64_t seed = 0;
  int N = 0;
  double n_a = 0, cpu_seconds = 0;  // 1/D^2; CPU seconds of the whole run (s)
  // The field force F(t) (params echo): force_amplitude at t >= ramp_time, force_start at t = 0 of a ramp
  // (NaN: no ramp), ramp_time (0: fixed force), time: the run length (tau).
  double force_amplitude = 0, force_start = kNaN, ramp_time = 0, time = 0;
  // summary: time-mean flow amplitude over [time_skip, time] (D/tau), nu_flow (ruptures per disk per unit
  // strain; NaN when V_mean = 0), rupture_rate (ruptures per tau).
  double V_mean = kNaN, nu_flow = kNaN, rupture_rate = kNaN;
  // summary.arrest: arrested at arrest_time (tau) under the force arrest_force = F(arrest_time) (F_c);
  // both NaN when the run never arrested.
  bool arrested = false;
  double arrest_time = kNaN, arrest_force = kNaN;

  bool ok() const { return status == "ok"; }
  // A decreasing ramp (ramp_time > 0, force_start > force_amplitude) whose hold at force_amplitude after
  // the ramp is shorter than the ramp (time - ramp_time < ramp_time, kept at the end of a ramp so the
  // arrest can be seen): the runs that read F_c from a ramp.
  bool decreasing_ramp() const;
  // A fixed force after a ramp held at least as long as the ramp (time - ramp_time >= ramp_time > 0):
  // force_amplitude held from ramp_time on, reached from force_start (from a flowing state when force_start
  // is above F_c).
  bool held_after_ramp() const { return ramp_time > 0 && time - ramp_time >= ramp_time; }
  // Held after a decreasing ramp: a flowing start when force_start is above F_c; the runs of the sustained
  // reading.
  bool held_after_flowing_start() const { return held_after_ramp() && force_start > force_amplitude; }
  // The ramp's rate of decrease (force_start - force_amplitude) / ramp_time in F_c per tau.
  double ramp_rate() const;
  // Arrested at t_a = 0: the flow never moved the cosine mode by the arrest distance, so the run never flowed.
  bool never_flowed() const { return arrested && !(arrest_time > 0); }
  // Arrested after flowing (t_a > 0): its arrest_force is a measurement of F_c.
  bool arrested_after_flow() const { return arrested && arrest_time > 0; }
};

// Reads a wgsim result of protocol cosine (docs/result-format.md). A result whose status is not "ok" gives a
// digest with that status, its parameters and no summary. Throws wetgran::ValidationError naming the JSON
// path of a missing or malformed field ("summary.arrest.force"), or params.protocol when the result is not
// a cosine run.
CosineDigest cosine_digest_from_result(const nlohmann::json& result, std::string id);

// The digest's table (wetgran/support/document.h): every field once, with its unit and meaning.
const document::Table<CosineDigest>& document_table(document::Tag<CosineDigest>);

nlohmann::json to_json(const CosineDigest& d);
// Inverse of to_json(CosineDigest); throws wetgran::ValidationError naming the JSON path on a malformed digest.
CosineDigest cosine_digest_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
