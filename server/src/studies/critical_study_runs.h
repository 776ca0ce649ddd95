// A critical-force study's stored runs read for its planner (analysis/critical_study_planner.h): which run is
// the range ramp and which are held runs (by their time_skip: 0 for the ramp, the held runs' ramp for the
// others), with their verdicts from the runs' cosine digests, and the CPU the study has spent.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "studies/critical_study_request.h"
#include "store/run_record.h"
#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/analysis/critical_study_planner.h"

namespace wetgran::server {

struct CriticalRuns {
  std::optional<analysis::CriticalRamp> ramp;
  std::vector<analysis::CriticalHeldRun> held;
};

// The digest of a done run; nullopt when its result cannot be read.
using CosineDigestOf = std::function<std::optional<analysis::CosineDigest>(const std::string& run_id)>;

// Cancelled runs are left out; queued and running ones are in flight (not finished).
CriticalRuns critical_runs(const CriticalStudyRequest& study, const std::vector<RunRow>& runs,
                           const CosineDigestOf& digest_of);

// CPU seconds of the study's finished runs, each trajectory once: a run extended by another finished run of the
// study is left out, since the extension's CPU time is the whole trajectory's (docs/engine.md, Extending a run).
double trajectory_cpu_seconds(const std::vector<RunRow>& runs);

}  // namespace wetgran::server
