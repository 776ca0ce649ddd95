// The persistent store: one SQLite file in WAL mode holding runs (the queue), their results, frames,
// analysis digests, sweeps, studies and idempotency keys. Store owns the file (its exclusive lock, the schema
// version and its migrations, the meta table) and the connections (StoreConnection), and exposes one part per
// kind of row over those connections: runs(), blobs(), digest_rows(), sweeps(), studies(). Prepared
// statements only; every state change is one transaction, and a result is written in the same transaction as
// the run's change to "done". Thread-safe. Every operation throws StoreError when SQLite fails; a write that
// fails has changed nothing (its transaction is rolled back), and write_state() says whether writes are
// failing now (disk full, ...).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/completion.h"
#include "store/digest_rows.h"
#include "store/result_blobs.h"
#include "store/run_record.h"
#include "store/run_rows.h"
#include "store/store_error.h"
#include "store/study_rows.h"
#include "store/sweep_rows.h"
#include "store/write_health.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

class StoreConnection;
namespace sql {
class Database;
}

struct StoreOptions {
  bool create = true;  // create the file if it does not exist
  int readers = 4;     // reader connections
  int max_attempts = 5;  // a run interrupted this many times (daemon crashes) is failed at startup
  // A cap on the file's size in database pages (PRAGMA max_page_count; 0: none). A write that needs more
  // fails as if the disk were full (StoreError::Kind::Full).
  std::int64_t max_pages = 0;
};

class Store {
 public:
  static constexpr int kSchemaVersion = 5;
  static constexpr std::int32_t kApplicationId = 0x57475244;  // "WGRD"

  // Opens or creates the store; takes an exclusive lock on it. Throws StoreError.
  explicit Store(const std::string& path, StoreOptions options = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }
  int schema_version() const;

  RunRows& runs() { return *runs_; }
  ResultBlobs& blobs() { return *blobs_; }
  DigestRows& digest_rows() { return *digests_; }
  SweepRows& sweeps() { return *sweeps_; }
  StudyRows& studies() { return *studies_; }

  // --- write health ---
  // Whether the last write that changed the store, or failed, failed with a storage fault.
  FaultEpisode write_state() const;
  // Records the time of this check in the meta table: a write that changes nothing else, to see whether
  // the store can be written again. Throws StoreError if not.
  void check_writable();

 private:
  void lock_file();
  void open_schema(sql::Database& db);
  void migrate(sql::Database& db, int from);

  std::string path_;
  StoreOptions options_;
  int lock_fd_ = -1;
  std::unique_ptr<StoreConnection> conn_;
  std::unique_ptr<DigestRows> digests_;
  std::unique_ptr<ResultBlobs> blobs_;
  std::unique_ptr<RunRows> runs_;
  std::unique_ptr<SweepRows> sweeps_;
  std::unique_ptr<StudyRows> studies_;
};

}  // namespace wetgran::server
