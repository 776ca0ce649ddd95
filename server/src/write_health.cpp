#include "write_health.h"

#include <cstdio>

#include "clock.h"
#include "log.h"

namespace wetgran::server {

void WriteHealth::failed(const StoreError& e) {
  bool first = false;
  {
    std::lock_guard<std::mutex> g(mu_);
    first = !state_.failing;
    if (first) {
      state_.failing = true;
      state_.since = now_seconds();
      state_.failures = 0;
    }
    state_.kind = e.kind();
    state_.reason = store_fault_reason(e.kind());
    ++state_.failures;
  }
  if (first) Log::warn(std::string("store writes failing: ") + store_fault_reason(e.kind()) + " (" + e.what() +
                       "); retrying");
}

void WriteHealth::succeeded() {
  WriteState ended;
  {
    std::lock_guard<std::mutex> g(mu_);
    if (!state_.failing) return;
    ended = state_;
    state_ = WriteState{};
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", now_seconds() - ended.since);
  Log::info("store writes recovered (" + std::to_string(ended.failures) + " failed writes in " + seconds + " s)");
}

WriteState WriteHealth::state() const {
  std::lock_guard<std::mutex> g(mu_);
  return state_;
}

}  // namespace wetgran::server
