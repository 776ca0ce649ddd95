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

  // --- the calls of the endpoints (api/) and the study manager (studies/), each forwarded to its part ---
  SubmitOutcome submit(const RunSpec& spec, int priority) { return runs_->submit(spec, priority); }
  SubmitOutcome extend(const std::string& parent, const RunSpec& spec, int priority) {
    return runs_->extend(parent, spec, priority);
  }
  std::optional<RunRow> get_run(const std::string& id) { return runs_->get_run(id); }
  std::vector<RunRow> list_runs(const RunFilter& filter, std::int64_t after_seq, int limit) {
    return runs_->list_runs(filter, after_seq, limit);
  }
  std::map<std::string, int> state_counts() { return runs_->state_counts(); }
  std::vector<PendingCount> pending(RunFilter f) { return runs_->pending(std::move(f)); }
  TransitionOutcome cancel(const std::string& id) { return runs_->cancel(id); }
  TransitionOutcome retry(const std::string& id) { return runs_->retry(id); }
  std::optional<Blob> result(const std::string& id) { return blobs_->result(id); }
  std::optional<BlobRef> blob_ref(const std::string& id, bool frame) { return blobs_->blob_ref(id, frame); }
  std::vector<DigestRow> digests(int variant, double eps, double L, std::optional<double> phi) {
    return digests_->digests(variant, eps, L, phi);
  }
  std::vector<CosineDigestRow> cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                              std::optional<double> L) {
    return digests_->cosine_digests(phi, eps, L);
  }
  std::uint64_t slice_generation(double eps, double L) const { return digests_->slice_generation(eps, L); }
  SweepOutcome create_sweep(const SweepRequest& request) { return sweeps_->create_sweep(request); }
  std::optional<SweepRow> get_sweep(const std::string& id) { return sweeps_->get_sweep(id); }
  std::vector<SweepRow> list_sweeps(std::int64_t after_seq, int limit) { return sweeps_->list_sweeps(after_seq, limit); }
  std::pair<StudyRow, std::vector<SubmitOutcome>> create_study(const nlohmann::json& request,
                                                               const nlohmann::json& progress,
                                                               const std::vector<RunSpec>& specs, int priority) {
    return studies_->create_study(request, progress, specs, priority);
  }
  std::optional<std::vector<SubmitOutcome>> add_study_runs(const std::string& id, const std::vector<RunSpec>& specs,
                                                           int priority, const nlohmann::json& progress,
                                                           const std::vector<std::optional<std::string>>& parents = {}) {
    return studies_->add_study_runs(id, specs, priority, progress, parents);
  }
  bool update_study(const std::string& id, StudyState state, const std::string& reason,
                    const nlohmann::json& progress) {
    return studies_->update_study(id, state, reason, progress);
  }
  std::optional<StudyRow> get_study(const std::string& id) { return studies_->get_study(id); }
  std::vector<StudyRow> list_studies(std::int64_t after_seq, int limit) {
    return studies_->list_studies(after_seq, limit);
  }
  std::vector<std::string> running_studies() { return studies_->running_studies(); }
  std::vector<RunRow> study_runs(const std::string& id) { return studies_->study_runs(id); }
  bool run_shared(const std::string& run_id, const std::string& study_id) {
    return studies_->run_shared(run_id, study_id);
  }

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
