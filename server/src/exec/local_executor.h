// LocalExecutor: N worker slots (cores) on this machine. A run with `threads` T takes T slots while its child
// process computes it (WorkerProcess: `wgsim --job`, the Slurm executor's entry point); a run with more
// threads than N can never start here (max_threads). One thread of the daemon watches each child. A run that crashes, hangs or exceeds
// its memory or CPU-time limit fails alone, with the reason; the daemon carries on. Cancelling a run kills
// its child at once, at any stage of the run. A run stopped while the store still wants it (the daemon
// shuts down) is interrupted instead: its child gets SIGTERM, writes a checkpoint and exits (SIGKILL after
// kWorkerStopGrace), and the checkpoint stays in the run's directory. A run interrupted so, or by a daemon
// that was killed, continues from its last checkpoint when the next daemon computes it again. A worker stopped
// by a SIGTERM from someone else keeps its checkpoint too (ExecutorOutcome::stopped_from_outside). A worker that
// cannot be started (work directory full or unwritable, --wgsim missing, no process) is reported as a worker
// fault (ExecutorOutcome::worker_fault), not as the run's failure. No error text that reaches the store names
// the work directory or the folder of final checkpoints.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "exec/executor.h"
#include "exec/worker_process.h"

namespace wetgran::server {

struct LocalOptions {
  std::filesystem::path wgsim = "wgsim";         // the worker program
  std::filesystem::path work_dir;                // one sub-directory per running run, removed after it
  std::uint64_t memory_bytes = 8ull << 30;       // address-space limit per worker (0: none)
  double cpu_factor = 10;                        // CPU-time limit = max(cpu_min_seconds, cpu_factor x estimate)
  double cpu_min_seconds = 600;
  double checkpoint_every_seconds = kDefaultCheckpointEverySeconds;  // CPU seconds between checkpoints (0: none)
  // Where a run that ends ok keeps its final checkpoint, <run id>.ckpt, for the runs that extend it
  // (final_checkpoint_path; empty: none kept, extending runs start from step 0).
  std::filesystem::path final_checkpoints;
  // Does the store still want this run computed (queued or running)? Asked once when a run's stop flag is set:
  // yes means the run is interrupted (daemon shutdown) and keeps its checkpoint, no that it was cancelled.
  // Unset: every stop is a cancel.
  std::function<bool(const std::string& run_id)> still_wanted;
};

// How long an interrupted worker may take to write its checkpoint and exit after SIGTERM before it is killed
// (its last periodic checkpoint then stays). A checkpoint of the largest admitted run (L = 2000, about 700 MB)
// is written in a few seconds.
inline constexpr std::chrono::seconds kWorkerStopGrace{10};

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(std::size_t workers, LocalOptions options, ExecutorSink& sink);
  ~LocalExecutor() override;

  std::string name() const override { return "local"; }
  std::size_t slots() const override { return workers_; }
  std::size_t slots_of(const RunSpec& spec) const override;
  std::optional<int> max_threads() const override;
  bool submit(ExecutorJob job) override;
  void shutdown() override;

  // The CPU-time limit of a run: max(cpu_min_seconds, cpu_factor x the cost model's estimate).
  double cpu_limit_seconds(const RunSpec& spec) const;

 private:
  void worker_loop();
  ExecutorOutcome execute(const ExecutorJob& job);
  // How watching a started worker ended: killed at the wall-clock limit, or interrupted (SIGTERM, its
  // checkpoint kept).
  struct WorkerWatch {
    bool over_wall = false, interrupted = false;
  };
  // Waits for the worker to end, passing its progress to the sink; kills it when the job is stopped (or
  // interrupts it, when the run is still wanted) and at `wall_limit` after wall0.
  WorkerWatch watch(WorkerProcess& worker, const ExecutorJob& job, std::chrono::steady_clock::time_point wall0,
                    std::chrono::duration<double> wall_limit);
  // The outcome of the worker that ended, as the watch saw it, into `out` (filled in steps: what is set when a
  // later step throws stays); a run's final checkpoint stays only for an ok run.
  void read_outcome(WorkerProcess& worker, const ExecutorJob& job, const WorkerLimits& limits, const WorkerWatch& w,
                    std::chrono::duration<double> wall_limit, const WorkerExtension& extension,
                    ExecutorOutcome& out) const;
  // A stopped run is interrupted (kept for the next daemon), not cancelled: the store still wants it.
  bool interruption(const std::string& run_id) const;
  // `text` with the work directory and the folder of final checkpoints named, not shown: a run's error
  // reaches API clients.
  std::string without_internal_paths(std::string text) const;

  std::size_t workers_;
  LocalOptions options_;
  ExecutorSink& sink_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<ExecutorJob> pending_;
  std::size_t used_ = 0;  // slots of the pending and computing jobs
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace wetgran::server
