// A run record: the job around one RunSpec (state, priority, timings, error), as stored and as served
// by GET /v1/runs/{id}. The identity of a run is its spec hash; priority is not part of it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/run/run_spec.h"
#include "wetgran/run/run_state.h"

namespace wetgran::server {

using wetgran::kRunStateNames;
using wetgran::RunState;

inline constexpr int kPriorityMin = -1000, kPriorityMax = 1000;

struct RunRow {
  std::int64_t seq = 0;  // insertion order (keyset pagination)
  std::string id;        // spec_hash of the canonical parameters
  RunState state = RunState::Queued;
  Protocol protocol = Protocol::Shear;
  int priority = 0;
  nlohmann::json params;  // to_json(RunSpec): every field, defaults filled in
  double created_at = 0;
  std::optional<double> started_at, finished_at, cpu_seconds, wall_seconds;
  std::string error;
  int attempts = 0;  // how many times the run was started
  std::vector<std::string> sweeps;
  std::optional<std::string> parent;  // the run this run extends (POST /v1/runs/{id}/extend)
  // About the run's last computation, set when it ended done or failed: a checkpoint it could not use, so that
  // it started from step 0 (the result's checkpoint_note). nullopt: nothing to say.
  std::optional<std::string> note;
};

// What only the scheduler knows about a running run.
struct LiveStatus {
  double progress = 0;                 // strain fraction 0..1
  std::optional<double> eta_seconds;   // remaining wall time: the cost model until 2 % progress, then the progress rate
  // Handed to an executor that has not started it yet (Slurm PENDING): the stored state is running (the
  // daemon no longer holds it), the record says executor_state "pending" with the executor's reason.
  bool waiting = false;
  std::string waiting_reason;
  // The computation has ended but the store could not record its outcome yet (disk full, ...): the
  // outcome is kept in memory and recorded once the store can be written; the record says
  // executor_state "storing".
  bool storing = false;
};

// The record served by the API. `live` is the scheduler's view when the run is running.
nlohmann::json run_record_json(const RunRow& r, const std::optional<LiveStatus>& live);

}  // namespace wetgran::server
