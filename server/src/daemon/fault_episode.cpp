#include "daemon/fault_episode.h"

#include <cstdio>

#include "daemon/clock.h"

namespace wetgran::server {

FaultEpisodes::Change FaultEpisodes::failed(const std::string& reason) {
  std::lock_guard<std::mutex> g(mu_);
  Change change = Change::Continued;
  if (!state_.failing) {
    state_.failing = true;
    state_.since = now_seconds();
    state_.failures = 0;
    change = Change::Started;
  } else if (state_.reason != reason) {
    change = Change::ReasonChanged;
  }
  state_.reason = reason;
  ++state_.failures;
  return change;
}

std::optional<FaultEpisode> FaultEpisodes::succeeded() {
  std::lock_guard<std::mutex> g(mu_);
  if (!state_.failing) return std::nullopt;
  FaultEpisode ended = state_;
  state_ = FaultEpisode{};
  return ended;
}

FaultEpisode FaultEpisodes::state() const {
  std::lock_guard<std::mutex> g(mu_);
  return state_;
}

std::string episode_summary(const FaultEpisode& ended, const std::string& what) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", now_seconds() - ended.since);
  return std::to_string(ended.failures) + " " + what + " in " + seconds + " s";
}

}  // namespace wetgran::server
