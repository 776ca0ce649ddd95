// FaultEpisodes: whether an operation the daemon depends on succeeds now (store writes, worker starts). The
// first failure starts an episode of failures; the next success ends it. GET /v1/health reports a running
// episode; its owner logs the start, a change of reason and the end, once each, so a fault that lasts never
// floods the log. Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace wetgran::server {

struct FaultEpisode {
  bool failing = false;
  // Of the episode, when failing:
  std::string reason;          // of the latest failure, as API clients see it (no paths)
  double since = 0;            // Unix seconds of its first failure
  std::uint64_t failures = 0;  // failures so far
};

class FaultEpisodes {
 public:
  enum class Change { Continued, Started, ReasonChanged };
  // A failure with `reason`: whether it started the episode or changed its reason.
  Change failed(const std::string& reason);
  // A success: the episode it ended, if one was running.
  std::optional<FaultEpisode> succeeded();
  FaultEpisode state() const;

 private:
  mutable std::mutex mu_;
  FaultEpisode state_;
};

// "N <what> in S s": the ended episode's failures and length, for its owner's log line.
std::string episode_summary(const FaultEpisode& ended, const std::string& what);

}  // namespace wetgran::server
