// The persistent store: one SQLite file in WAL mode holding runs (the queue), their results, frames,
// analysis digests, sweeps and idempotency keys. Prepared statements only; a schema version with
// migrations; every state change is one transaction, and a result is written in the same transaction
// as the run's change to "done". Thread-safe: one writer connection and a small pool of readers.
// Every operation throws StoreError when SQLite fails; a write that fails has changed nothing (its
// transaction is rolled back), and write_state() says whether writes are failing now (disk full, ...).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/run_record.h"
#include "studies/study_state.h"
#include "store/store_error.h"
#include "wetgran/stored_result.h"
#include "store/write_health.h"
#include "wetgran/run_spec.h"

namespace wetgran::server {

namespace sql {
class Database;
}

// Digest variants stored per done run (wetgran/stored_result.h).
using wetgran::kDigestVariants;
using wetgran::digest_variant;

// A stored, possibly compressed document.
struct Blob {
  std::string encoding;  // "gzip" or "identity"
  std::string data;
};

// Where a done run's stored result or frame is, to read it in pieces (Store::read_piece) rather than whole.
// A done run's result and frame are written once, with the change to done, and never rewritten.
struct BlobRef {
  std::string run_id;
  std::int64_t run_seq = 0;
  bool frame = false;    // the frame column, else the result
  std::string encoding;  // "gzip" or "identity"
  std::int64_t size = 0;  // stored bytes
};

// Everything written when a run becomes done.
struct Completion {
  Blob result;                 // result JSON without its frame
  std::optional<Blob> frame;   // the frame JSON, if the run kept one
  double cpu_seconds = 0, wall_seconds = 0;
  std::array<std::optional<std::string>, kDigestVariants> digests;  // digest JSON per variant (shear runs)
  std::optional<std::string> cosine_digest;                          // the digest JSON of a cosine run
  std::optional<std::string> note;  // the result's checkpoint_note: the run's record shows it (RunRow::note)
};

enum class SubmitKind { Created, Existing, Requeued };
struct SubmitOutcome {
  RunRow run;
  SubmitKind kind = SubmitKind::Created;
};

enum class Transition { Ok, NotFound, WrongState };
struct TransitionOutcome {
  Transition status = Transition::NotFound;
  std::optional<RunState> previous;  // state before the transition (when found)
  std::optional<RunRow> run;         // after the transition (when found)
};

struct RunFilter {
  std::optional<RunState> state;
  std::optional<Protocol> protocol;
  std::optional<double> phi, eps, L;
  std::optional<double> shear_rate;  // selects shear runs only: a parameter of that protocol
  std::optional<std::string> sweep;  // sweep id
  std::optional<std::string> study;  // study id
  // Run parameters (names from the run-parameter table) and the canonical values a run's params must hold.
  std::vector<std::pair<std::string, nlohmann::json>> params;
};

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

// What Store::claim_next_if does with a queued run offered to it.
enum class ClaimDecision { Claim, Wait, Skip };

// Queued and running counts for one (phi, shear_rate) of an (eps, L) slice.
struct PendingCount {
  double phi = 0, shear_rate = 0;
  int queued = 0, running = 0;
};

struct DigestRow {
  double phi = 0;
  std::string json;
  std::string run_id;
};

// The stored digest of one done cosine run.
struct CosineDigestRow {
  std::string id;
  double phi = 0, eps = 0, L = 0;
  std::string json;
};

// A study (docs/api.md, Studies): its request as posted, its state (running or how it ended) and the
// planner's last document (progress: estimate, decisions, history).
struct StudyRow {
  std::int64_t seq = 0;
  std::string id;
  nlohmann::json request;
  StudyState state = StudyState::Running;
  std::string reason;
  double created_at = 0, updated_at = 0;
  nlohmann::json progress = nlohmann::json::object();
};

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

  // --- submission ---
  // New spec: a queued run. Existing: returned as is, except a cancelled one, which is queued again
  // (attempts back to 0).
  SubmitOutcome submit(const RunSpec& spec, int priority);
  // The run with `spec`, extending the run `parent` (POST /v1/runs/{id}/extend): as submit, and a run it
  // creates records its parent.
  SubmitOutcome extend(const std::string& parent, const RunSpec& spec, int priority);
  // A sweep and its runs in one transaction; with an idempotency key seen before, the earlier sweep.
  SweepOutcome create_sweep(const SweepRequest& request);
  // Inserts a run directly as done with its completion (imports, benchmarks). Existing ids are skipped.
  bool import_done(const RunSpec& spec, int priority, const Completion& completion, double created_at);

  // --- queries ---
  std::optional<RunRow> get_run(const std::string& id);
  // Runs with seq > after_seq matching the filter, in seq order, at most limit.
  std::vector<RunRow> list_runs(const RunFilter& filter, std::int64_t after_seq, int limit);
  std::optional<SweepRow> get_sweep(const std::string& id);
  std::vector<SweepRow> list_sweeps(std::int64_t after_seq, int limit);
  std::optional<Blob> result(const std::string& id);
  std::optional<Blob> frame(const std::string& id);
  // The stored result (frame = false) or frame of a done run, without reading it; nullopt when the run is not
  // done or kept no frame.
  std::optional<BlobRef> blob_ref(const std::string& id, bool frame);
  // At most n stored bytes of the blob at offset (fewer at its end), in one short read transaction. Throws
  // std::runtime_error when the run is no longer done or its blob is no longer the one `ref` describes (so a
  // reader never gets bytes of two different blobs), StoreError when SQLite fails.
  std::string read_piece(const BlobRef& ref, std::int64_t offset, std::size_t n);
  std::map<std::string, int> state_counts();
  // Stored digests of done shear runs for (eps, L[, phi]) in one variant, ordered by phi.
  std::vector<DigestRow> digests(int variant, double eps, double L, std::optional<double> phi);
  // ids and phi of done shear runs for (eps, L[, phi]) (to recompute digests for other filter options).
  std::vector<std::pair<std::string, double>> done_runs(double eps, double L, std::optional<double> phi);
  // Queued and running shear runs that the filter selects (its state and protocol are ignored), per (phi,
  // shear_rate): what the fits of that selection still wait for.
  std::vector<PendingCount> pending(RunFilter f);
  // The digests of done cosine runs that have one, at the given phi, eps, L (each optional: all), ordered by
  // eps, L, phi, then submission.
  std::vector<CosineDigestRow> cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                              std::optional<double> L);
  // Changes (after the commit) whenever a run of the (eps, L) slice becomes done: caches of digests
  // and fits over that slice are valid while it stays the same.
  std::uint64_t slice_generation(double eps, double L) const;

  // --- state changes (each one transaction) ---
  // The next queued run (highest priority, FIFO within a priority) becomes running.
  std::optional<RunRow> claim_next();
  // The queued runs in that order are offered to `decide` until it says Claim (that run becomes running and is
  // returned) or Wait (nothing is claimed); Skip passes over a run, which stays queued in its place.
  std::optional<RunRow> claim_next_if(const std::function<ClaimDecision(const RunRow&)>& decide);
  // running -> done with its result, frame and digests. False if the run is no longer running.
  bool complete(const std::string& id, const Completion& completion);
  // running -> failed with its reason (and the note on its computation, RunRow::note).
  bool fail(const std::string& id, const std::string& error, double cpu_seconds, double wall_seconds,
            const std::optional<std::string>& note = std::nullopt);
  // running -> queued (a run interrupted by a shutdown), keeping its place in the queue.
  bool requeue(const std::string& id);
  // running -> queued for a claim whose computation never started (attempts - 1), keeping its place.
  bool unclaim(const std::string& id);
  // queued|running -> cancelled.
  TransitionOutcome cancel(const std::string& id);
  // failed|cancelled -> queued (attempts back to 0).
  TransitionOutcome retry(const std::string& id);
  // At startup: every running run is queued again (or failed after max_attempts). Returns {requeued, failed}.
  std::pair<int, int> recover_interrupted();

  // --- studies ---
  // A running study and its starting runs (submitted as POST /v1/runs does, sharing existing runs), in one
  // transaction.
  std::pair<StudyRow, std::vector<SubmitOutcome>> create_study(const nlohmann::json& request,
                                                               const nlohmann::json& progress,
                                                               const std::vector<RunSpec>& specs, int priority);
  // More runs of a running study and its new progress, in one transaction; nullopt (nothing changed) when the
  // study is no longer running. parents, when given, has one entry per spec: the run it extends (as extend),
  // or nullopt for a run from step 0.
  std::optional<std::vector<SubmitOutcome>> add_study_runs(const std::string& id, const std::vector<RunSpec>& specs,
                                                           int priority, const nlohmann::json& progress,
                                                           const std::vector<std::optional<std::string>>& parents = {});
  // A running study's progress and, unless state is Running, how it ended. False when it was not running.
  bool update_study(const std::string& id, StudyState state, const std::string& reason,
                    const nlohmann::json& progress);
  std::optional<StudyRow> get_study(const std::string& id);
  std::vector<StudyRow> list_studies(std::int64_t after_seq, int limit);
  std::vector<std::string> running_studies();
  // The study's runs in submission order.
  std::vector<RunRow> study_runs(const std::string& id);
  // Whether a run belongs to a sweep or to a study other than `study_id`.
  bool run_shared(const std::string& run_id, const std::string& study_id);

  // --- write health ---
  // Whether the last write that changed the store, or failed, failed with a storage fault.
  FaultEpisode write_state() const { return health_.state(); }
  // Records the time of this check in the meta table: a write that changes nothing else, to see whether
  // the store can be written again. Throws StoreError if not.
  void check_writable();

 private:
  struct Reader;
  template <class F>
  auto with_reader(F&& f);
  // Runs f with the writer connection locked and keeps health_ up to date.
  template <class F>
  auto with_writer(F&& f);
  void lock_file();
  void open_schema();
  void migrate(int from);
  std::optional<RunRow> get_run_on(sql::Database& db, const std::string& id);
  // One run's state change, in one transaction: NotFound, WrongState (with the row) unless its state is one of
  // `from`, else `update` (the UPDATE statement of the change) and Ok with the row as it is afterwards.
  TransitionOutcome transition(const std::string& id, std::initializer_list<RunState> from,
                               const std::function<void(sql::Database&, const RunRow&)>& update);
  std::optional<SweepRow> get_sweep_on(sql::Database& db, const std::string& where_id, std::int64_t where_seq);
  SubmitOutcome submit_locked(const RunSpec& spec, int priority, double now, const std::string* parent = nullptr);
  SweepOutcome create_sweep_locked(sql::Database& db, const SweepRequest& request);
  // Returns the (eps, L) of the run, or nullopt if it was not running.
  std::optional<std::pair<double, double>> complete_locked(const std::string& id, const Completion& completion);
  void bump_slice(const std::pair<double, double>& slice);

  std::string path_;
  StoreOptions options_;
  int lock_fd_ = -1;
  std::mutex write_mu_;
  std::unique_ptr<sql::Database> writer_;
  std::vector<std::unique_ptr<Reader>> readers_;
  std::int64_t next_queue_order_ = 1;  // guarded by write_mu_
  WriteHealth health_;
  mutable std::mutex generation_mu_;
  std::map<std::pair<double, double>, std::uint64_t> slice_generation_;
  std::uint64_t generation_counter_ = 0;
};

}  // namespace wetgran::server
