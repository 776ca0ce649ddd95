// Survival of the flow under a held force (docs/analysis.md, Critical-force studies): of the trajectories
// held at one force, the fraction still flowing against the time since the hold began, read from their arrest
// times. A trajectory is observed up to its newest finished run's hold; the curve runs to the shortest of
// those, where every trajectory is still observed. Units: force F_c, time tau.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wetgran/analysis/critical_study_planner.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis {

struct SurvivalPoint {
  double time = 0;      // since the hold began (tau)
  double flowing = 1;   // fraction of the trajectories still flowing just after `time`
};

struct ForceSurvival {
  double force = 0;
  int trajectories = 0;
  double observed_to = 0;                          // the shortest observed hold (tau)
  std::vector<std::optional<double>> arrest_times;  // per trajectory, seed order; nullopt: flowing at its end
  // From time 0 (a trajectory that arrested in the ramp before the hold counts as arrested at 0), a step at
  // each arrest, to observed_to.
  std::vector<SurvivalPoint> curve;
};

// Per held force, ascending, from the finished runs that gave a result; a trajectory is read from its run of
// the longest hold.
std::vector<ForceSurvival> survival_curves(const std::vector<CriticalHeldRun>& held);

// Their tables (wetgran/support/document.h): {force, trajectories, observed_to, arrest_times: [t or null],
// survival: [{time, flowing}]}, the ForceSurvival component of the OpenAPI document.
const document::Table<SurvivalPoint>& document_table(document::Tag<SurvivalPoint>);
const document::Table<ForceSurvival>& document_table(document::Tag<ForceSurvival>);

nlohmann::json to_json(const ForceSurvival& s);
ForceSurvival force_survival_from_json(const nlohmann::json& j, const std::string& path = "");

}  // namespace wetgran::analysis
