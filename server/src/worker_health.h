// WorkerHealth: whether workers can be started now (local: the work directory takes writes, --wgsim can be
// executed, processes can be created; Slurm: the spool directory takes writes). The first worker fault
// (ExecutorOutcome::worker_fault) starts an episode; a worker that starts after it ends it. The start, a change of
// reason and the end are each logged once, so a fault that lasts never floods the log. Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

namespace wetgran::server {

struct WorkerFaultState {
  bool failing = false;
  // Of the episode, when failing:
  std::string reason;          // of the latest fault, without paths (GET /v1/health shows it)
  double since = 0;            // Unix seconds of its first fault
  std::uint64_t failures = 0;  // workers that could not start so far
};

class WorkerHealth {
 public:
  // `detail` (with paths) goes to the log only.
  void failed(const std::string& reason, const std::string& detail);
  void succeeded();
  WorkerFaultState state() const;

 private:
  mutable std::mutex mu_;
  WorkerFaultState state_;
};

}  // namespace wetgran::server
