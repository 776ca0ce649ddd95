// SlurmExecutor: runs each run as a task of a Slurm job array, `wgsim --job job.json --out result.json
// --progress-file progress.json` with the checkpoint and extension options (worker_args, the local workers'
// command line) in a spool directory shared between the daemon and the compute nodes.
// Same Executor interface as the local pool: the RunQueue claims runs, the executor submits them
// (batched into one `sbatch --array` per burst of claims), polls squeue / scontrol / sacct -c, reports
// progress from the progress file and the outcome from the result file, then removes the spool files.
//
// Spool layout (--spool DIR):
//   DIR/runs/<run id>/job.json       the run's parameters (written by the daemon)
//   DIR/runs/<run id>/parent.json    the parameters of the run it extends, if it extends one
//   DIR/runs/<run id>/worker.args    wgsim's arguments, one a line (written by the daemon, read by task.sh)
//   DIR/runs/<run id>/slurm.json     {"job": "<array id>_<task>", "array": ..., "task": ..., "batch": ...,
//                                     "resubmits": n}; between a resubmission's decision and its sbatch only
//                                    {"resubmits": n, "previous": "<array id>_<task>"}
//   DIR/runs/<run id>/progress.json  written by wgsim while it runs
//   DIR/runs/<run id>/result.json    written by wgsim (atomically) when it ends
//   DIR/runs/<run id>/worker.log     wgsim's stderr
//   DIR/runs/<run id>/checkpoint.bin the run's state, kept while it runs: a task started again (requeued by
//                                    Slurm, or resubmitted after TIMEOUT, PREEMPTED or NODE_FAIL) continues from it
//   DIR/batches/<batch>/{runs.list,task.sh,slurm-<task>.out}   one job array
// Restart safety: slurm.json is the stored job id. After a daemon restart the run is claimed again and
// submit() finds slurm.json: it re-attaches to the job (or ingests the result that arrived meanwhile)
// instead of submitting a second job. Spool directories of runs the store no longer wants (cancelled
// while the daemon was down, already done) are cleaned up and their jobs cancelled.
// Daemon shutdown does not cancel Slurm jobs: they keep running and are re-attached at the next start.
// A task that Slurm ended at its time limit (TIMEOUT), preempted or lost with its node is submitted again, at
// most max_resubmits times, in the same run directory: wgsim got SIGTERM (or its node died) and continues from
// its checkpoint. A run that ends ok keeps its final checkpoint in final_checkpoints for the runs that extend it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "exec/executor.h"
#include "exec/slurm_job_state.h"
#include "exec/worker_process.h"

namespace wetgran::server {

struct SlurmOptions {
  std::filesystem::path spool = "wetgran-spool";  // shared with the compute nodes (same path there)
  std::filesystem::path wgsim = "wgsim";          // the worker program as seen from the compute nodes
  double checkpoint_every_seconds = kDefaultCheckpointEverySeconds;  // CPU seconds between checkpoints (0: none)
  std::size_t max_jobs = 200;                     // runs handed to Slurm at once (the executor's slots)
  std::string partition;                          // empty: the cluster's default
  int cpus_per_task = 1;                          // at least; a run with more threads gets one CPU per thread
  std::optional<double> time_limit_minutes;       // fixed limit; default: estimated per array
  double time_margin = 3.0;                       // estimated limit = margin x expected cost + 2 min
  std::string job_name = "wetgran";
  std::vector<std::string> sbatch_args;           // extra sbatch options, passed as given
  std::chrono::milliseconds poll_interval{1000};
  std::chrono::milliseconds batch_window{250};    // claims arriving within this window share an array
  std::size_t max_array = 1000;                   // tasks per array (MaxArraySize on most clusters)
  // Submissions of a run again after Slurm ended its task at the time limit, preempted it or lost its node
  // (slurm::resubmittable); the run fails with Slurm's reason after that many.
  int max_resubmits = 3;
  // Where a run that ends ok keeps its final checkpoint, <run id>.ckpt, for the runs that extend it; the
  // compute nodes write it, so it must be at the same path there (final_checkpoint_path; empty: none kept).
  std::filesystem::path final_checkpoints;
  // Commands (tests may point them at wrappers).
  std::string sbatch = "sbatch", squeue = "squeue", scontrol = "scontrol", scancel = "scancel", sacct = "sacct";
  // Does the store still want this run computed (queued or running)? Used before scancel (a stop flag
  // set by a shutdown must not cancel the Slurm job) and to clean up orphaned spool directories.
  std::function<bool(const std::string& run_id)> still_wanted;
};

// --- pure helpers (unit-tested) ---
namespace slurm {

// Expected wall seconds of a run on one core: the cost model's CPU seconds (wetgran/run/run_cost.h).
double estimated_seconds(const RunSpec& spec);
// The --time value in whole minutes for runs of this cost.
long time_limit_minutes(double expected_seconds, double margin);
// The --cpus-per-task of a run: one CPU per thread, and at least `configured` (--slurm-cpus).
int cpus_per_task(const RunSpec& spec, int configured);

struct JobInfo {
  std::string id;      // "<array id>_<task>" (or a plain id)
  std::string state;   // Slurm's word (COMPLETED, FAILED, TIMEOUT, NODE_FAIL, CANCELLED, ...)
  std::string reason;  // Slurm's Reason (None, NonZeroExitCode, Resources, ...)
  std::string exit_code;  // "2:0"
};
// `squeue -h -r -o '%i|%T|%r'` lines.
std::vector<JobInfo> parse_squeue(const std::string& text);
// `scontrol -o show job ID` lines (one job per line, Key=Value words).
std::vector<JobInfo> parse_scontrol(const std::string& text);
// `sacct -c -n -P -o JobID,State,ExitCode` lines.
std::vector<JobInfo> parse_sacct(const std::string& text);

// Whether a task that ended in this Slurm state is submitted again to continue from its checkpoint: TIMEOUT
// (only with checkpoints: without them the run would start over and meet the same limit), PREEMPTED, NODE_FAIL.
bool resubmittable(const std::string& slurm_state, bool checkpoints);

// The reason a run failed, from the Slurm state and what the worker left behind.
std::string failure_reason(const JobInfo& info, const std::string& worker_log_tail);

}  // namespace slurm

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(SlurmOptions options, ExecutorSink& sink);
  ~SlurmExecutor() override;

  std::string name() const override { return "slurm"; }
  std::size_t slots() const override { return options_.max_jobs; }
  // A run is one Slurm job whatever its threads: Slurm allocates its CPUs (slurm::cpus_per_task), and
  // --slurm-max-jobs bounds the jobs in Slurm's queue, not the cluster's cores.
  std::size_t slots_of(const RunSpec&) const override { return 1; }
  std::optional<int> max_threads() const override { return std::nullopt; }
  bool submit(ExecutorJob job) override;
  // Stops polling; every tracked run is reported as interrupted (the RunQueue queues it again) while
  // its Slurm job keeps running, to be re-attached by the next daemon.
  void shutdown() override;

  // Checks Slurm is reachable (squeue answers); the message says what is wrong.
  static std::optional<std::string> check_reachable(const SlurmOptions& options);

 private:
  // The Slurm task of a submitted run.
  struct Task {
    std::string id;     // "<array>_<task>"
    std::string array;  // "<array>"
  };
  struct Tracked {
    ExecutorJob job;
    std::filesystem::path dir;
    slurm::Stage stage = slurm::Stage::Waiting;
    std::optional<Task> task;  // once submitted (Submitted, Cancelling), or re-attached after a restart
    std::string batch;         // the batch directory of its array; empty while it has none
    std::chrono::steady_clock::time_point since;  // submitted (or attached)
    int missing_polls = 0;  // not in squeue and no final state known yet
    // When a final state was first seen for a task whose worker was stopped by a signal (result "cancelled"):
    // Slurm shows such a state for a moment while it requeues the task (kInterruptedGrace).
    std::optional<std::chrono::steady_clock::time_point> interrupted_since;
    int resubmits = 0;      // submissions after a resubmittable end (kept in slurm.json across restarts)
  };

  void loop();
  // Submits the runs as job arrays, one per --cpus-per-task among them (a job array has one).
  void flush_batches(const std::vector<std::string>& ids);
  void flush_batch(std::vector<std::string> ids, int cpus);
  // The runs still tracked among `ids` with their spool directories written (a run whose directory cannot be
  // written is finished with a worker fault), and the longest expected cost among them.
  std::vector<std::string> prepare_runs(const std::vector<std::string>& ids, double& expected_seconds);
  // sbatch of the array of `runs` in `bdir`; its array id, or nullopt when sbatch failed (the runs are then
  // finished with its error).
  std::optional<std::string> submit_array(const std::filesystem::path& bdir, const std::vector<std::string>& runs,
                                          long minutes, int cpus);
  // slurm.json of each run of the array, and its task in tracked_.
  void record_tasks(const std::vector<std::string>& runs, const std::string& array_id, const std::string& batch);
  // One run seen by a poll: its id, directory, stage and task.
  struct Snap {
    std::string run_id;
    std::filesystem::path dir;
    slurm::Stage stage;
    std::optional<Task> task;
  };
  void poll_once();
  // The states squeue lists for this executor's jobs; nullopt when squeue failed.
  std::optional<std::map<std::string, slurm::JobInfo>> live_jobs();
  // The final states scontrol knows for the arrays of the tracked runs squeue no longer lists.
  std::map<std::string, slurm::JobInfo> ended_jobs(const std::vector<Snap>& snaps,
                                                    const std::map<std::string, slurm::JobInfo>& live);
  // A pending or running task: the run's waiting state and progress.
  void report_live(const Snap& s, const slurm::JobInfo& info);
  // The final state of a task gone from squeue and scontrol: the job-completion record (sacct), if any.
  std::optional<slurm::JobInfo> completion_record(const Snap& s);
  // Whether a final state is to be acted on now: a missing state only after a few polls, the state of a stopped
  // worker only once it has lasted kInterruptedGrace (Slurm may be requeueing the task).
  bool settled(const Snap& s, const std::optional<slurm::JobInfo>& info);
  // The run's outcome from its files and final state, reported (finish).
  void conclude(const Snap& s, const std::optional<slurm::JobInfo>& info);
  void handle_cancels();
  void cleanup_orphans();
  // Submits the run again after its task ended so (slurm::resubmittable), unless it used up max_resubmits or
  // left a result of its own; true when it did.
  bool resubmit(const std::string& run_id, const slurm::JobInfo& info);
  // Removes a batch's directory when no tracked run belongs to it any more.
  void release_batch(const std::string& batch);
  void finish(const std::string& run_id, ExecutorOutcome outcome);
  ExecutorOutcome outcome_from_files(const Tracked& t, const slurm::JobInfo* info);
  std::filesystem::path run_dir(const std::string& run_id) const;

  SlurmOptions options_;
  ExecutorSink& sink_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, Tracked> tracked_;  // by run id
  std::vector<std::string> unsubmitted_;    // run ids waiting for the next array
  std::chrono::steady_clock::time_point first_unsubmitted_;
  bool stopping_ = false;
  std::thread thread_;
  std::chrono::steady_clock::time_point last_cleanup_{};
};

}  // namespace wetgran::server
