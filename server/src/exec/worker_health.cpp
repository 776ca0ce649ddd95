#include "exec/worker_health.h"

#include "daemon/log.h"

namespace wetgran::server {

void WorkerHealth::failed(const std::string& reason, const std::string& detail) {
  if (episodes_.failed(reason) != FaultEpisodes::Change::Continued)
    Log::warn("workers cannot start: " + reason + " (" + detail + "); the runs stay queued, retrying");
}

void WorkerHealth::succeeded() {
  if (const auto ended = episodes_.succeeded())
    Log::info("workers start again (" + episode_summary(*ended, "could not start") + ")");
}

}  // namespace wetgran::server
