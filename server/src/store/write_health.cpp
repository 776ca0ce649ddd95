#include "store/write_health.h"

#include "daemon/log.h"

namespace wetgran::server {

void WriteHealth::failed(const StoreError& e) {
  const std::string reason = store_fault_reason(e.kind());
  if (episodes_.failed(reason) == FaultEpisodes::Change::Started)
    Log::warn("store writes failing: " + reason + " (" + e.what() + "); retrying");
}

void WriteHealth::succeeded() {
  if (const auto ended = episodes_.succeeded())
    Log::info("store writes recovered (" + episode_summary(*ended, "failed writes") + ")");
}

}  // namespace wetgran::server
