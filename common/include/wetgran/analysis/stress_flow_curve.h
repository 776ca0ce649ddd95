// The flow curve under stress control (docs/analysis.md, Stress runs): the runs of the stress protocol at one
// (phi, eps, L), grouped by imposed stress. A trajectory is a held stress and a seed (of one start: from rest
// or after flow); its runs of different holds extend one another (docs/engine.md, Extending a run), and its
// longest finished run stands for it in the levels. Per stress the steady shear rate (each trajectory's
// summary.shear_rate_mean, the mean over its measured part; mean and Student-t error over the flowing seeds,
// mean_with_t_stderr), the arrested trajectories listed as arrested (rate 0) with their arrest times; and the
// two thresholds of held stresses, each bracketed by held_bracket.h's rule (the critical force's) at the
// longest hold H of its runs: the static yield stress sigma_y from held stresses started at rest, the arrest
// stress sigma_a^stress from held stresses after a flowing start (a ramp down from stress_start > stress), and
// their ratio. A threshold has converged when no trajectory at its bracket's ends has another verdict at H/2
// than at H (doubling the hold from H/2 changed nothing). The rate-controlled fit a + b shear_rate^2 of the
// same point sits beside it when shear runs are given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/arrest_fit.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis {

inline constexpr char kStressProtocol[] = "stress";

// True when the result's params.protocol is "stress".
bool is_stress_result(const nlohmann::json& result);

// One stress run reduced to what the flow curve reads.
struct StressDigest {
  std::string id;
  double phi = 0, eps = 0, L = 0;
  std::uint64_t seed = 0;
  double stress = 0;          // params.stress, the held stress at the end (F_c/D)
  bool after_flow = false;    // a ramp down from stress_start > stress: held after a flowing start
  double held_from = 0;       // tau the hold begins: params.ramp_time with a ramp, else 0
  double hold = 0;            // tau the stress is held: params.time - held_from
  double arrest_window = 0;   // params.arrest_window (tau)
  bool arrested = false;      // summary.arrest.arrested
  std::optional<double> arrest_time;  // tau since the run began (summary.arrest.time)
  double shear_rate_mean = 0;         // 1/tau
};
// Throws ValidationError naming the path of a missing or malformed field, or params.protocol when the result is
// not a stress run; an unfinished run (status not "ok") is refused naming status.
StressDigest stress_digest_from_result(const nlohmann::json& result, const std::string& id);

struct StressLevel {
  double stress = 0;
  Estimate shear_rate;  // over the flowing runs (1/tau), err with the Student-t factor
  int flowing = 0;
  struct Arrested {
    std::string id;
    std::uint64_t seed = 0;
    double time = 0;
  };
  std::vector<Arrested> arrested;  // rate 0
};

// A trajectory of a threshold's held stresses and its verdict at the threshold's hold H.
struct StressTrajectory {
  double stress = 0;
  std::uint64_t seed = 0;
  std::string run;      // its longest finished run
  double hold = 0;      // that run's hold (tau)
  std::string verdict;  // at H: "arrested", "flowing" or "unknown" (flowing at a hold short of H)
};

// A threshold between arrested and flowing held stresses by held_bracket.h's rule at the hold H: a stress is
// arrested when more than half of its trajectories are (each one's verdict at H known); above, the lowest
// flowing stress; below, the highest arrested stress below it (none when no such stress was run).
struct StressBracket {
  std::optional<double> below, above;
  std::optional<double> hold;      // H, the longest hold of the runs (tau); none without runs
  bool converged = false;          // closed, and no verdict at its ends changed from hold H/2 to H
  std::vector<std::string> changed;  // the ends' trajectories whose verdict at H/2 is not that at H
  std::optional<double> value;     // (below + above) / 2 when closed
  std::optional<double> err;       // sqrt(half_width^2 + seed_err^2), held_bracket.h's error
  std::vector<StressTrajectory> trajectories;  // by stress, then seed
  bool closed() const { return below && above && *below < *above; }
};

struct StressFlowCurve {
  PointKey key;
  std::vector<StressLevel> from_rest, after_flow;  // by stress, ascending
  StressBracket yield, arrest;                     // sigma_y (from rest), sigma_a^stress (after flow)
  // sigma_y / sigma_a^stress from the brackets' midpoints, when both are closed.
  std::optional<double> ratio;
  std::optional<nlohmann::json> shear_fit;  // the rate-controlled Fit document of the point (fit.h)
  std::vector<std::string> warnings;
};

StressFlowCurve stress_flow_curve(const PointKey& key, const std::vector<StressDigest>& runs);
// Sets c.shear_fit to the Fit document of the point's shear runs `shear` (fit_point under `opt`); without
// runs it stays null, and shear runs that give no fit say why in c.warnings.
void add_shear_fit(StressFlowCurve& c, const std::vector<RunDigest>& shear, const FitOptions& opt);

// The document's field tables (wetgran/support/document.h): the StressFlowCurve component of the OpenAPI
// document and the JSON that wgsim fit --stress and GET /v1/stress-flow write.
const document::Table<StressLevel::Arrested>& document_table(document::Tag<StressLevel::Arrested>);
const document::Table<StressLevel>& document_table(document::Tag<StressLevel>);
const document::Table<StressTrajectory>& document_table(document::Tag<StressTrajectory>);
const document::Table<StressBracket>& document_table(document::Tag<StressBracket>);
const document::Table<StressFlowCurve>& document_table(document::Tag<StressFlowCurve>);

// {phi, eps, L, from_rest: [...], after_flow: [...], sigma_y: {below, above, hold, converged, changed, value,
// err, trajectories}, sigma_a_stress: {...}, ratio, shear_fit, warnings}; each level {stress, shear_rate,
// shear_rate_err, flowing, arrested: [{id, seed, time}]}.
nlohmann::json to_json(const StressFlowCurve& c);
// Reads the document back; a malformed one throws ValidationError naming the JSON path of the field.
StressFlowCurve stress_flow_curve_from_json(const nlohmann::json& j);
// The plain-text table of the curve (wgsim fit --stress --table).
std::string stress_table(const StressFlowCurve& c);

}  // namespace wetgran::analysis
