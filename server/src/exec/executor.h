// Executor: where runs are computed. The scheduler hands it jobs (never more than slots() slots' worth at
// once: a job takes slots_of(its spec) slots until it has reported on_finished) and hears back through an
// ExecutorSink. Both executors run `wgsim --job job.json --out result.json` per run:
// the local one as child processes of the daemon (local_executor.h), the Slurm one as tasks of job arrays
// (slurm_executor.h). Executors know nothing about the store or HTTP.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/run/stored_result.h"

namespace wetgran::server {

// The run a run extends (POST /v1/runs/{id}/extend).
struct ParentRun {
  std::string id;
  RunSpec spec;
};

struct ExecutorJob {
  std::string run_id;
  RunSpec spec;
  std::shared_ptr<std::atomic<bool>> stop;  // set by the scheduler to cancel; the executor honours it
  // A run that extends a finished run: the local executor's worker continues from that run's final
  // checkpoint when it has one (docs/server.md, Extending runs); otherwise the run starts from step 0.
  std::optional<ParentRun> parent;
};

struct ExecutorOutcome {
  // true: `result` has the fields of the engine's result that the daemon reads (StoredResult::fields: status
  // "ok", "failed" or "cancelled", error, cpu_seconds, wall_seconds, checkpoint_note), and an ok result's stored
  // form is in `bodies`. false: the job could not produce a result (exception, worker crash, result files that
  // cannot be used); `error` says why.
  bool has_result = false;
  nlohmann::json result;
  std::optional<StoredBodies> bodies;
  std::string error;
  // Not empty: the job was not computed for a reason of this machine, not of the run -- the work directory cannot
  // be written, the worker program is missing, a worker process cannot be started. The run goes back to the queue
  // as it was, and the scheduler waits before it starts runs again (run_queue.h, Worker faults). This text says
  // why without naming a path (the health report shows it); `error` has the details for the daemon's log.
  std::string worker_fault;
  // The worker ended "cancelled" by a SIGTERM or SIGINT the executor did not send (an administrator, a system
  // tool): its checkpoint is kept, and the run is queued again to continue from it.
  bool stopped_from_outside = false;
  double cpu_seconds = 0, wall_seconds = 0;  // as measured by the executor
};

class ExecutorSink {
 public:
  virtual ~ExecutorSink() = default;
  // Both may be called from executor threads; on_finished exactly once per accepted job.
  virtual void on_progress(const std::string& run_id, const Progress& progress) = 0;
  virtual void on_finished(const std::string& run_id, ExecutorOutcome outcome) = 0;
  // The executor holds the job but it has not started (a batch system's queue: Slurm PENDING, with its
  // reason), or, with waiting = false, it has started. Executors that start at once never call it.
  virtual void on_waiting(const std::string& run_id, bool waiting, const std::string& reason) = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  virtual std::size_t slots() const = 0;  // slots in all (local: cores; Slurm: jobs handed to Slurm at once)
  // The slots a run takes while the executor holds it (local: its threads; Slurm: one).
  virtual std::size_t slots_of(const RunSpec& spec) const = 0;
  // The most threads a run may have to be computed here at all; nullopt: no limit beyond the parameter's range.
  virtual std::optional<int> max_threads() const = 0;
  // Takes the job if its slots are free (never blocks); false when full or shut down.
  virtual bool submit(ExecutorJob job) = 0;
  // Stops accepting jobs and waits until every accepted job has reported on_finished.
  virtual void shutdown() = 0;
};

}  // namespace wetgran::server
