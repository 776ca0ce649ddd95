// RunQueue: moves runs from the store's persistent queue to an executor and their outcomes back.
// The store holds the queue (state 'queued', ordered by priority, then FIFO); the RunQueue claims the
// next run whenever the executor has free slots for it (Executor::slots_of: a local run takes one slot per
// thread), keeps what only it knows about running runs
// (progress, ETA, the stop flag) and ingests the outcome: done (result in the same transaction),
// failed (with its reason), cancelled (by a user) or interrupted (by a shutdown: queued again).
//
// Order: strict. The run at the head of the queue waits until enough slots are free for it, and nothing
// behind it is claimed meanwhile, so a wide run is never overtaken (no starvation); the price is cores idle
// until enough running runs have ended. A queued run that needs more slots than the executor has at all
// (stored by a daemon with more --workers) is passed over and stays queued, logged once.
//
// Storage faults (disk full, I/O error, read-only, locked; see StoreError): an outcome the store cannot
// record is kept in memory ("waiting") and recorded once the store can be written; meanwhile no new run
// is claimed. While store writes fail, the dispatcher retries with exponential back-off (kStoreRetryFirst,
// doubling, at most kStoreRetryCap); a write that succeeds elsewhere (an API request) ends the back-off.
//
// Worker faults (ExecutorOutcome::worker_fault: the work directory full or unwritable, the worker program
// missing, no process): the run goes back to its place in the queue (its attempt does not count) and no run is
// claimed until the back-off says (kWorkerRetryFirst, doubling, at most kWorkerRetryCap); the run claimed then
// tries again. The episode, logged once and shown by GET /v1/health (worker_fault_state), ends when a run
// claimed during it starts: it reports progress or ends without a worker fault.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "exec/backoff.h"
#include "exec/executor.h"
#include "exec/run_outcome.h"
#include "store/run_record.h"
#include "store/store.h"
#include "exec/worker_health.h"

namespace wetgran::server {

// Waits of the dispatcher: its poll for queued runs, and the back-off while store writes fail.
inline constexpr std::chrono::seconds kDispatchPoll{1};
inline constexpr std::chrono::seconds kStoreRetryFirst{1};
inline constexpr std::chrono::seconds kStoreRetryCap{30};
inline constexpr std::chrono::seconds kWorkerRetryFirst{1};
inline constexpr std::chrono::seconds kWorkerRetryCap{30};
// An outcome the store refuses for another reason than a storage fault (a bug) is retried this many
// times; a result is then recorded as the run's failure instead, anything else given up (the run stays
// running in the store until the next start queues it again).
inline constexpr int kOutcomeInternalTries = 3;

class RunQueue final : public ExecutorSink {
 public:
  explicit RunQueue(Store& store);
  ~RunQueue() override;

  // The executor must be constructed with this RunQueue as its sink, then attached before start().
  void attach(Executor& executor) { executor_ = &executor; }
  void start();
  void notify();  // something may have been queued
  // A running run was cancelled in the store: stop its computation.
  void stop_run(const std::string& run_id);
  // Running (computing) or waiting for its outcome to be stored; nullopt otherwise.
  std::optional<LiveStatus> live(const std::string& run_id) const;
  std::size_t running() const;
  // Slots the running runs take (at most slots()).
  std::size_t slots_in_use() const;
  // Outcomes kept in memory because the store could not record them yet.
  std::size_t outcomes_waiting() const;
  // Whether workers can be started now (Worker faults above).
  FaultEpisode worker_fault_state() const { return worker_health_.state(); }
  std::string executor_name() const { return executor_ ? executor_->name() : "none"; }
  std::size_t slots() const { return executor_ ? executor_->slots() : 0; }
  // Stops dispatching new runs and asks the running ones to stop (they will be queued again); returns at once.
  void begin_shutdown();
  // Stops dispatching, stops running computations and waits for them; they are queued again. Outcomes
  // still waiting get one last attempt; those the store still refuses stay running in the store, and
  // the next start queues them again. Must be called while the executor is alive; the destructor only
  // stops the dispatcher.
  void shutdown();

  void on_progress(const std::string& run_id, const Progress& progress) override;
  void on_finished(const std::string& run_id, ExecutorOutcome outcome) override;
  void on_waiting(const std::string& run_id, bool waiting, const std::string& reason) override;

 private:
  struct Live {
    std::shared_ptr<std::atomic<bool>> stop;
    std::size_t slots = 1;  // Executor::slots_of its spec
    std::chrono::steady_clock::time_point started;
    double progress = 0;
    double estimated_seconds = 0;  // the cost model's CPU time (wetgran/run/run_cost.h): the ETA until progress says more
    bool cancelled_by_user = false;
    bool waiting = false;  // in the executor's own queue (Slurm PENDING), not yet computing
    std::string waiting_reason;
    bool probe = false;  // claimed while workers could not start: its start ends that episode
  };
  struct Waiting {
    RunOutcome outcome;
    int tries = 0;           // failed attempts to record it
    int internal_fails = 0;  // of those, not storage faults
  };
  void dispatch_loop();
  // Each returns false when a store write failed (the dispatcher then backs off).
  bool claim_runs();         // with mu_ held
  bool dispatch_one();       // with mu_ held; false also when nothing was claimed
  std::size_t used_slots_locked() const;
  // The live entry of a run claimed to compute `spec` on `slots` worker slots, from now.
  Live live_entry(const RunSpec& spec, std::size_t slots) const;
  // The run `row` extends (row.parent), with its parameters; nullopt when they cannot be read (logged).
  std::optional<ParentRun> parent_of(const RunRow& row);
  bool retry_waiting(std::unique_lock<std::mutex>& lk);  // unlocks while writing
  bool check_store(std::unique_lock<std::mutex>& lk);    // unlocks while writing
  // Records the outcome; false if it must wait (logged once per run). True also when it is given up.
  bool try_record(const std::string& run_id, Waiting& w);
  // With mu_ held: records the outcome of a claim that did not start, or keeps it waiting.
  void settle_claim(const std::string& run_id, RunOutcome outcome);

  Store& store_;
  Executor* executor_ = nullptr;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, Live> live_;
  std::map<std::string, std::shared_ptr<Waiting>> waiting_;
  std::set<std::string> too_wide_;  // queued runs passed over because they need more slots than there are (logged)
  Backoff backoff_{kStoreRetryFirst, kStoreRetryCap};  // dispatcher thread only
  Backoff worker_backoff_{kWorkerRetryFirst, kWorkerRetryCap};  // with mu_ held
  WorkerHealth worker_health_;
  // With mu_ held: a worker could not start (counted once per back-off step), or a probe started.
  void worker_fault_locked(const ExecutorOutcome& outcome);
  void worker_started_locked(Live& entry);
  bool wake_ = true;
  bool stopping_ = false;
  std::thread dispatcher_;
};

}  // namespace wetgran::server
