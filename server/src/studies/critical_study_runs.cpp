#include "studies/critical_study_runs.h"

#include <algorithm>
#include <set>

namespace wetgran::server {

CriticalRuns critical_runs(const CriticalStudyRequest& study, const std::vector<RunRow>& runs,
                           const CosineDigestOf& digest_of) {
  CriticalRuns out;
  for (const auto& r : runs) {
    if (r.state == RunState::Cancelled) continue;
    const bool finished = r.state == RunState::Done || r.state == RunState::Failed;
    std::optional<analysis::CosineDigest> d;
    if (r.state == RunState::Done) d = digest_of(r.id);
    const bool ok = d && d->ok();
    const std::string error = r.state == RunState::Failed ? r.error
                              : !d                        ? std::string("its result cannot be read")
                              : !ok                       ? d->error
                                                          : std::string();
    const double time_skip = r.params.at("time_skip").get<double>();
    if (time_skip == 0) {
      analysis::CriticalRamp ramp;
      ramp.id = r.id;
      ramp.finished = finished;
      ramp.ok = ok;
      ramp.error = error;
      if (ok) {
        ramp.arrested = d->arrested;
        ramp.arrest_time = d->arrest_time;
        ramp.arrest_force = d->arrest_force;
      }
      ramp.cpu_seconds = r.cpu_seconds.value_or(0);
      out.ramp = ramp;
      continue;
    }
    analysis::CriticalHeldRun h;
    h.id = r.id;
    h.force = r.params.at("force_amplitude").get<double>();
    h.seed = r.params.at("seed").get<std::uint64_t>();
    h.hold = r.params.at("time").get<double>() - study.hold_ramp_time;
    h.finished = finished;
    h.ok = ok;
    h.error = error;
    if (ok) {
      h.arrested = d->arrested;
      if (d->arrested) h.arrest_time = std::max(0.0, d->arrest_time - study.hold_ramp_time);
    }
    h.cpu_seconds = r.cpu_seconds.value_or(0);
    out.held.push_back(h);
  }
  return out;
}

double trajectory_cpu_seconds(const std::vector<RunRow>& runs) {
  std::set<std::string> extended;  // parents of a finished run of the study
  for (const auto& r : runs)
    if (r.parent && r.cpu_seconds && r.state != RunState::Cancelled) extended.insert(*r.parent);
  double s = 0;
  for (const auto& r : runs)
    if (r.state != RunState::Cancelled && !extended.count(r.id)) s += r.cpu_seconds.value_or(0);
  return s;
}

}  // namespace wetgran::server
