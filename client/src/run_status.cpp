#include "run_status.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "format.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_state.h"

namespace wgclient {

using wetgran::RunState;

std::optional<double> parse_iso8601(const std::string& text) {
  std::tm tm{};
  int ms = 0;
  int n = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                      &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms);
  if (n < 6) return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm);
  if (t == static_cast<std::time_t>(-1)) return std::nullopt;
  return static_cast<double>(t) + (n == 7 ? ms / 1000.0 : 0.0);
}

double now_unix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Status status_of_run(const nlohmann::json& r) {
  Status s;
  s.id = r.value("id", std::string());
  s.state = r.value("state", std::string("unknown"));
  s.progress = number_at(r, "progress").value_or(0);
  s.eta = number_at(r, "eta_seconds");
  s.cpu = number_at(r, "cpu_seconds");
  if (const auto state = wetgran::kRunStateNames.find(s.state)) {
    s.finished = wetgran::has_ended(*state);
    s.done = *state == RunState::Done;
    s.failed = *state == RunState::Failed;
    s.cancelled = *state == RunState::Cancelled;
    s.queued = *state == RunState::Queued;
    s.running = *state == RunState::Running;
  }
  // Handed to Slurm but waiting in its queue: say so rather than "running" at 0 %.
  if (s.running && r.value("executor_state", "") == "pending") {
    const std::string reason = r.value("executor_reason", "");
    s.state = "pending" + (reason.empty() ? std::string() : " (" + reason + ")");
  }
  if (r.contains("error") && r["error"].is_string()) s.error = r["error"].get<std::string>();
  s.params = r.value("params", nlohmann::json::object());
  const auto default_protocol = wetgran::run_parameter("protocol").default_value.get<std::string>();
  s.protocol = r.value("protocol", s.params.value("protocol", default_protocol));
  s.record = r;
  if (s.finished) s.eta.reset();
  return s;
}

Status status_of_sweep(const nlohmann::json& j, double now) {
  Status s;
  s.sweep = true;
  s.id = j.value("id", std::string());
  const auto counts = j.value("counts", nlohmann::json::object());
  auto count = [&](RunState state) {
    const char* k = to_string(state);
    return counts.contains(k) && counts[k].is_number() ? counts[k].get<int>() : 0;
  };
  s.done = count(RunState::Done);
  s.failed = count(RunState::Failed);
  s.cancelled = count(RunState::Cancelled);
  s.queued = count(RunState::Queued);
  s.running = count(RunState::Running);
  s.total = j.value("total", s.done + s.failed + s.cancelled + s.queued + s.running);
  s.finished = s.queued + s.running == 0;
  s.progress = number_at(j, "progress").value_or(s.total > 0 ? static_cast<double>(s.done) / s.total : 1.0);
  s.params = j.value("request", nlohmann::json::object());
  s.record = j;
  const RunState summary = s.finished ? (s.failed > 0 ? RunState::Failed : s.cancelled > 0 ? RunState::Cancelled : RunState::Done)
                                      : (s.running > 0 ? RunState::Running : RunState::Queued);
  s.state = to_string(summary);

  double cpu = 0, eta_running = 0;
  bool any_cpu = false;
  for (const auto& r : j.value("runs", nlohmann::json::array())) {
    if (auto c = number_at(r, "cpu_seconds")) cpu += *c, any_cpu = true;
    if (r.value("state", "") == to_string(RunState::Running)) eta_running = std::max(eta_running, number_at(r, "eta_seconds").value_or(0));
  }
  if (any_cpu) s.cpu = cpu;
  if (!s.finished) {
    if (s.queued == 0 && eta_running > 0) {
      s.eta = eta_running;  // only running runs left: the slowest one decides
    } else if (auto created = parse_iso8601(j.value("created_at", std::string())); created && s.progress > 0.01) {
      s.eta = std::max(0.0, (now - *created) * (1 - s.progress) / s.progress);  // extrapolated from the sweep's age
    }
  }
  return s;
}

Status fetch_status(const Api& api, const std::string& id) {
  if (is_run_id(id)) return status_of_run(api.get("/v1/runs/" + id));
  return status_of_sweep(api.get("/v1/sweeps/" + percent_encode(id)), now_unix());
}

}  // namespace wgclient
