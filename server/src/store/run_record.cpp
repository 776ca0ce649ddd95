#include "store/run_record.h"

#include "daemon/clock.h"

namespace wetgran::server {

nlohmann::json run_record_json(const RunRow& r, const std::optional<LiveStatus>& live) {
  nlohmann::json j;
  j["id"] = r.id;
  j["state"] = to_string(r.state);
  j["protocol"] = to_string(r.protocol);
  double progress = 0;
  nlohmann::json eta = nullptr;
  if (r.state == RunState::Done) {
    progress = 1;
    eta = 0.0;
  } else if (r.state == RunState::Running && live) {
    progress = live->progress;
    if (live->eta_seconds) eta = *live->eta_seconds;
  }
  j["progress"] = progress;
  j["eta_seconds"] = eta;
  if (r.state == RunState::Running && live) {
    j["executor_state"] = live->storing ? "storing" : live->waiting ? "pending" : "running";
    if (live->waiting && !live->waiting_reason.empty()) j["executor_reason"] = live->waiting_reason;
    if (live->storing) j["executor_reason"] = "computed; the store cannot be written now, the outcome is stored once it can";
  }
  j["params"] = r.params;
  j["priority"] = r.priority;
  j["created_at"] = iso8601(r.created_at);
  j["started_at"] = iso8601_or_null(r.started_at);
  j["finished_at"] = iso8601_or_null(r.finished_at);
  j["cpu_seconds"] = r.cpu_seconds ? nlohmann::json(*r.cpu_seconds) : nlohmann::json(nullptr);
  j["wall_seconds"] = r.wall_seconds ? nlohmann::json(*r.wall_seconds) : nlohmann::json(nullptr);
  j["error"] = r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  j["attempts"] = r.attempts;
  j["sweeps"] = r.sweeps;
  j["parent"] = r.parent ? nlohmann::json(*r.parent) : nlohmann::json(nullptr);
  j["note"] = r.note ? nlohmann::json(*r.note) : nlohmann::json(nullptr);
  return j;
}

}  // namespace wetgran::server
