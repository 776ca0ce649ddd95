// The sweeps and sweep_runs tables: a sweep is a posted grid of runs, created with its runs in one transaction,
// with an optional idempotency key; the runs are shared with other sweeps and studies by run identity.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/run_rows.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

class StoreConnection;
namespace sql {
class Database;
}

struct SweepRow {
  std::int64_t seq = 0;
  std::string id;
  nlohmann::json request;
  double created_at = 0;
  std::optional<std::string> idempotency_key;
  std::map<std::string, int> counts;  // per state
  int total = 0;
};

struct SweepRequest {
  nlohmann::json request;                      // as posted (for the record)
  std::vector<RunSpec> specs;                  // the expanded grid
  int priority = 0;
  std::optional<std::string> idempotency_key;  // Idempotency-Key header
  std::string request_hash;                    // of the canonical request body, to detect key reuse
};

// Created: a new sweep; Reused: the same request (without an Idempotency-Key) as an earlier sweep, which
// is returned with its runs submitted again (cancelled ones queued again, done ones kept); Replayed: the
// same Idempotency-Key and request; KeyReused: the same key with another request (nothing changed).
enum class SweepStatus { Created, Reused, Replayed, KeyReused };
struct SweepOutcome {
  SweepStatus status = SweepStatus::Created;
  SweepRow sweep;
  std::vector<SubmitOutcome> runs;  // in grid order (Created, Reused, Replayed) / empty for KeyReused
};

class SweepRows {
 public:
  // `runs` submits a sweep's runs inside the sweep's transaction.
  SweepRows(StoreConnection& conn, RunRows& runs) : conn_(conn), runs_(runs) {}

  // A sweep and its runs in one transaction; with an idempotency key seen before, the earlier sweep.
  SweepOutcome create_sweep(const SweepRequest& request);
  std::optional<SweepRow> get_sweep(const std::string& id);
  std::vector<SweepRow> list_sweeps(std::int64_t after_seq, int limit);

 private:
  SweepOutcome create_sweep_locked(sql::Database& db, const SweepRequest& request);
  // The sweep whose id is `where_id` or whose seq is `where_seq`, with its runs' counts per state.
  static std::optional<SweepRow> get_sweep_on(sql::Database& db, const std::string& where_id, std::int64_t where_seq);

  StoreConnection& conn_;
  RunRows& runs_;
};

}  // namespace wetgran::server
