// GET /v1/health: the daemon's state as one document (docs/api.md), described by its field table
// (wetgran/support/document.h), from which its writer, its reader and the Health component of the OpenAPI
// document come. The fields of a fault episode (store_*, worker_*) are there only while the episode runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "wetgran/support/document.h"

namespace wetgran::server {

struct HealthAnswer {
  std::string version, engine_version;
  int schema_version = 0;  // of the store
  std::string executor;
  std::size_t workers = 0, running = 0, slots_in_use = 0;
  std::map<std::string, int> runs;  // state -> runs
  std::size_t outcomes_waiting = 0;
  std::string store = "ok";  // "ok" or "write-failing"
  std::optional<std::string> store_reason, store_failing_since;
  std::optional<std::uint64_t> store_failed_writes;
  std::string worker_start = "ok";  // "ok" or "failing"
  std::optional<std::string> worker_reason, worker_failing_since;
  std::optional<std::uint64_t> worker_failed_starts;
  double uptime_seconds = 0;
  std::string auth = "none";  // "none" or "bearer"
};

const document::Table<HealthAnswer>& document_table(document::Tag<HealthAnswer>);

}  // namespace wetgran::server
