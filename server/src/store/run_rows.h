// The runs table: the persistent queue. Submission (a run's identity is its spec hash), the queries over runs,
// and every state change of a run as one transaction; the change to done writes the run's result blobs and
// digests in that same transaction.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/completion.h"
#include "store/run_record.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

class DigestRows;
class StoreConnection;
namespace sql {
class Database;
}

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

// What RunRows::claim_next_if does with a queued run offered to it.
enum class ClaimDecision { Claim, Wait, Skip };

// Queued and running counts for one (phi, shear_rate) of an (eps, L) slice.
struct PendingCount {
  double phi = 0, shear_rate = 0;
  int queued = 0, running = 0;
};

class RunRows {
 public:
  // Reads the next place in the queue from the runs table (throws sql::Error); `digests` gets the slice of
  // each run that becomes done; a run interrupted `max_attempts` times is failed by recover_interrupted.
  RunRows(StoreConnection& conn, DigestRows& digests, int max_attempts);

  // --- submission ---
  // New spec: a queued run. Existing: returned as is, except a cancelled one, which is queued again
  // (attempts back to 0).
  SubmitOutcome submit(const RunSpec& spec, int priority);
  // The run with `spec`, extending the run `parent` (POST /v1/runs/{id}/extend): as submit, and a run it
  // creates records its parent.
  SubmitOutcome extend(const std::string& parent, const RunSpec& spec, int priority);
  // Inserts a run directly as done with its completion (imports, benchmarks). Existing ids are skipped.
  bool import_done(const RunSpec& spec, int priority, const Completion& completion, double created_at);

  // --- queries ---
  std::optional<RunRow> get_run(const std::string& id);
  // Runs with seq > after_seq matching the filter, in seq order, at most limit.
  std::vector<RunRow> list_runs(const RunFilter& filter, std::int64_t after_seq, int limit);
  // The number of runs in each state (every state named, 0 when none).
  std::map<std::string, int> state_counts();
  // Queued and running shear runs that the filter selects (its state and protocol are ignored), per (phi,
  // shear_rate): what the fits of that selection still wait for.
  std::vector<PendingCount> pending(RunFilter f);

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

  // --- for the writes of other parts (sweeps, studies) that submit runs in their own transaction ---
  // The run with id `id` on connection `db`.
  static std::optional<RunRow> get_run_on(sql::Database& db, const std::string& id);
  // submit on the writer connection `db`, inside the caller's with_writer and transaction; `parent` as extend.
  SubmitOutcome submit_locked(sql::Database& db, const RunSpec& spec, int priority, double now,
                              const std::string* parent = nullptr);

 private:
  // One run's state change, in one transaction: NotFound, WrongState (with the row) unless its state is one of
  // `from`, else `update` (the UPDATE statement of the change) and Ok with the row as it is afterwards.
  TransitionOutcome transition(const std::string& id, std::initializer_list<RunState> from,
                               const std::function<void(sql::Database&, const RunRow&)>& update);
  // running -> done inside the caller's transaction. Returns the run's (eps, L), or nullopt if it was not running.
  std::optional<std::pair<double, double>> complete_locked(sql::Database& db, const std::string& id,
                                                           const Completion& completion);

  StoreConnection& conn_;
  DigestRows& digests_;
  int max_attempts_;
  std::int64_t next_queue_order_ = 1;  // guarded by the write lock
};

}  // namespace wetgran::server
