// WorkerHealth: whether workers can be started now (local: the work directory takes writes, --wgsim can be
// executed, processes can be created; Slurm: the spool directory takes writes). The first worker fault
// (ExecutorOutcome::worker_fault) starts an episode (fault_episode.h); a worker that starts after it ends it.
// The start, a change of reason and the end are logged once each.
#pragma once

#include <string>

#include "daemon/fault_episode.h"

namespace wetgran::server {

class WorkerHealth {
 public:
  // `reason` has no paths (GET /v1/health shows it); `detail` (with paths) goes to the log only.
  void failed(const std::string& reason, const std::string& detail);
  void succeeded();
  FaultEpisode state() const { return episodes_.state(); }

 private:
  FaultEpisodes episodes_;
};

}  // namespace wetgran::server
