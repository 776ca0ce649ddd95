#include "worker_health.h"

#include <cstdio>

#include "clock.h"
#include "log.h"

namespace wetgran::server {

void WorkerHealth::failed(const std::string& reason, const std::string& detail) {
  bool first = false, changed = false;
  {
    std::lock_guard<std::mutex> g(mu_);
    first = !state_.failing;
    changed = !first && state_.reason != reason;
    if (first) {
      state_.failing = true;
      state_.since = now_seconds();
      state_.failures = 0;
    }
    state_.reason = reason;
    ++state_.failures;
  }
  if (first || changed)
    Log::warn("workers cannot start: " + reason + " (" + detail + "); the runs stay queued, retrying");
}

void WorkerHealth::succeeded() {
  WorkerFaultState ended;
  {
    std::lock_guard<std::mutex> g(mu_);
    if (!state_.failing) return;
    ended = state_;
    state_ = WorkerFaultState{};
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", now_seconds() - ended.since);
  Log::info("workers start again (" + std::to_string(ended.failures) + " could not start in " + seconds + " s)");
}

WorkerFaultState WorkerHealth::state() const {
  std::lock_guard<std::mutex> g(mu_);
  return state_;
}

}  // namespace wetgran::server
