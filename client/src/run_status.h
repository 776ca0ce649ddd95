// One line of `status`: a run record (GET /v1/runs/{id}) or a sweep (GET /v1/sweeps/{id}) reduced to
// what a table or a progress bar shows.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api.h"

namespace wgclient {

struct Status {
  std::string id;
  bool sweep = false;
  std::string state;               // run: queued|running|done|failed|cancelled; sweep: the same, summarised
  double progress = 0;             // 0..1
  std::optional<double> eta;       // seconds
  std::optional<double> cpu;       // seconds (a sweep: summed over its finished runs)
  bool finished = false;           // nothing left to wait for
  int total = 1, done = 0, failed = 0, cancelled = 0, queued = 0, running = 0;
  std::string protocol;            // a run's protocol (the default from daemons that name none); sweeps: empty
  std::string error;               // a run's reason, when failed
  nlohmann::json params;           // a run's params; a sweep's request
  nlohmann::json record;           // the document as the server sent it

  bool ok() const { return finished && done == total; }
};

Status status_of_run(const nlohmann::json& record);
// now_unix: wall-clock seconds, for the ETA extrapolated from the sweep's age.
Status status_of_sweep(const nlohmann::json& sweep, double now_unix);
// GET the run or the sweep, by the shape of the id (is_run_id).
Status fetch_status(const Api& api, const std::string& id);

// "2026-01-02T03:04:05.678Z" -> unix seconds; nullopt when malformed.
std::optional<double> parse_iso8601(const std::string& text);
double now_unix();

}  // namespace wgclient
