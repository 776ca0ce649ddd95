// RunQueue: moves runs from the store's persistent queue to an executor and their outcomes back.
// The store holds the queue (state 'queued', ordered by priority, then FIFO); the RunQueue claims the
// next run whenever the executor has a free slot, keeps what only it knows about running runs
// (progress, ETA, the stop flag) and ingests the outcome: done (result in the same transaction),
// failed (with its reason), cancelled (by a user) or interrupted (by a shutdown: queued again).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "executor.h"
#include "run_record.h"
#include "store.h"

namespace wetgran::server {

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
  std::optional<LiveStatus> live(const std::string& run_id) const;
  std::size_t running() const;
  std::string executor_name() const { return executor_ ? executor_->name() : "none"; }
  std::size_t slots() const { return executor_ ? executor_->slots() : 0; }
  // Stops dispatching new runs and asks the running ones to stop (they will be queued again); returns at once.
  void begin_shutdown();
  // Stops dispatching, stops running computations and waits for them; they are queued again. Must be
  // called while the executor is alive; the destructor only stops the dispatcher.
  void shutdown();

  void on_progress(const std::string& run_id, const Progress& progress) override;
  void on_finished(const std::string& run_id, ExecutorOutcome outcome) override;
  void on_waiting(const std::string& run_id, bool waiting, const std::string& reason) override;

 private:
  struct Live {
    std::shared_ptr<std::atomic<bool>> stop;
    std::chrono::steady_clock::time_point started;
    double progress = 0;
    bool cancelled_by_user = false;
    bool waiting = false;  // in the executor's own queue (Slurm PENDING), not yet computing
    std::string waiting_reason;
  };
  void dispatch_loop();
  bool dispatch_one();

  Store& store_;
  Executor* executor_ = nullptr;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, Live> live_;
  bool wake_ = true;
  bool stopping_ = false;
  std::thread dispatcher_;
};

}  // namespace wetgran::server
