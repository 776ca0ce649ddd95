// WorkerProcess: one run computed in a child process, `wgsim --job job.json --out result.json --ingest-files
// --progress-file progress.json --quiet` plus the checkpoint options (worker_checkpoint_args) in the run's own
// directory (worker_files.h) — the entry point the Slurm executor also uses. A crash, a hang or a memory
// blow-up of the engine ends that child alone; the daemon reads what it left behind and records why it ended.
//
// The child runs in its own process group with an address-space and a CPU-time limit (setrlimit), its
// descriptors other than stdin/stdout/stderr closed, and is killed when the thread that started it dies
// (PR_SET_PDEATHSIG), so a daemon killed with kill -9 leaves no orphaned runs behind.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "exec/executor.h"

namespace wetgran::server {

// A worker keeps its run's state in this file of the run's directory and continues from it when the run is
// started again (after the daemon, the node or the Slurm job was killed): wgsim --checkpoint/--resume
// (docs/engine.md, Checkpoints). wgsim removes it once the result is written.
inline constexpr const char* kCheckpointFileName = "checkpoint.bin";
// CPU seconds of a run between its checkpoints, unless wgserverd --checkpoint-every says otherwise.
inline constexpr double kDefaultCheckpointEverySeconds = 120;

// wgsim's options for that: `--checkpoint checkpoint.bin --resume checkpoint.bin --checkpoint-every S`
// (S in CPU seconds of the run); none when `every_seconds` is 0 (checkpoints off).
std::vector<std::string> worker_checkpoint_args(double every_seconds);

// Empties a run's directory except its checkpoint (a missing directory is left missing); whether a
// checkpoint is there.
bool clear_run_dir_but_checkpoint(const std::filesystem::path& dir);

// Extending runs (docs/server.md, Extending runs): where the worker keeps its run's final state, and the final
// state of the run it extends, which it continues from (`wgsim --final-checkpoint FILE`, and `--parent-job
// parent.json --continue-from FILE` with the parent's parameters in parent.json). Absolute paths.
struct WorkerExtension {
  std::filesystem::path final_checkpoint;   // empty: not kept
  std::filesystem::path parent_checkpoint;  // empty: the run extends none
  nlohmann::json parent_params;             // the parameters of that run
};

// The final checkpoint of run `run_id` in the folder `final_checkpoints`.
inline std::filesystem::path final_checkpoint_path(const std::filesystem::path& final_checkpoints,
                                                   const std::string& run_id) {
  return final_checkpoints / (run_id + ".ckpt");
}

// The extension of a job whose final checkpoints are kept in the folder `final_checkpoints` (absolute; empty:
// none kept, and an extending run starts from step 0).
WorkerExtension worker_extension(const std::filesystem::path& final_checkpoints, const ExecutorJob& job);

// wgsim's arguments (after the program) for a run in its own directory: `--job job.json --out result.json
// --ingest-files --progress-file progress.json --quiet` (the result's stored form, wetgran/run/stored_result.h, is
// what the daemon reads of it), the checkpoint options and the extension's. Local workers and Slurm
// tasks run exactly these.
std::vector<std::string> worker_args(double checkpoint_every_seconds, const WorkerExtension& extension);

// Writes the inputs those arguments name into the run's directory: job.json, and parent.json for an extension.
void write_worker_inputs(const std::filesystem::path& dir, const nlohmann::json& job, const WorkerExtension& extension);

// Only a run that ended ok keeps its final state (a failed or cancelled one has none to give): removes the final
// checkpoint a worker left unless `outcome` is an ok result.
void drop_final_checkpoint_unless_ok(const ExecutorOutcome& outcome, const WorkerExtension& extension);

struct WorkerLimits {
  std::uint64_t memory_bytes = 0;  // address space of the child (RLIMIT_AS); 0 = unlimited
  double cpu_seconds = 0;          // CPU time of the child (RLIMIT_CPU, rounded up to whole seconds); 0 = unlimited
};

// A worker that cannot be started for a reason of this machine, not of its run (ExecutorOutcome::worker_fault):
// what() has the details (paths included), reason() says it without paths.
class WorkerStartError : public std::runtime_error {
 public:
  WorkerStartError(std::string reason, const std::string& detail)
      : std::runtime_error(detail), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// How a child ended, as waitpid/wait4 reported it, plus what it left in its directory.
struct WorkerExit {
  int wait_status = 0;            // as from waitpid
  double cpu_seconds = 0;         // user + system time of the child (rusage)
  std::optional<StoredResult> result;  // the stored form of result.json, if written (read_stored_result)
  std::string result_problem;          // result.json was written, but its stored form cannot be used: why
  std::string log_tail;           // last line of worker.log
  bool killed_by_us = false;      // kill() or terminate() was called (cancel, shutdown, wall-clock limit)
};

// Turns a child's end into the executor's outcome: the result when the worker wrote one (ok, failed with the
// engine's reason, cancelled), otherwise a failure naming the cause: "worker killed by signal 11 (SIGSEGV)",
// "exceeded the CPU-time limit of 600 s", "exceeded the memory limit of 4096 MiB", "invalid parameters: ...".
// A child that could not run its program (exit code 127), that could not write its files (its last message is
// a full, read-only or over-quota disk's) or that a file-size limit stopped (SIGXFSZ) is a worker fault instead.
// A result.json whose stored form cannot be used makes the run fail with that reason. The result's bodies are
// moved out of `exit`.
ExecutorOutcome outcome_of(WorkerExit& exit, const WorkerLimits& limits);

class WorkerProcess {
 public:
  // Creates `dir` (emptying it, except for a checkpoint an earlier attempt of the run left), writes job.json
  // (and parent.json) and starts the child, checkpointing every `checkpoint_every_seconds` CPU seconds (0:
  // never). Throws WorkerStartError when it cannot (the directory cannot be written, the program cannot be
  // executed, no process can be started); what was written is removed then.
  WorkerProcess(const std::filesystem::path& wgsim, const std::filesystem::path& dir, const nlohmann::json& job,
                const WorkerLimits& limits, double checkpoint_every_seconds, const WorkerExtension& extension = {});
  ~WorkerProcess();  // kills and reaps the child if it is still running, removes the directory (see keep_checkpoint)
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  // Waits up to `timeout` for the child to end; true once it has (then exit() is valid).
  bool wait(std::chrono::milliseconds timeout);
  // SIGKILL to the child's process group, at once, at any stage of the run.
  void kill();
  // SIGTERM to the child's process group: wgsim writes a checkpoint and a result "cancelled", then exits.
  void terminate();
  // The destructor then keeps the run's checkpoint in its directory (the run is computed again later and
  // continues from it) instead of removing the directory.
  void keep_checkpoint() { keep_checkpoint_ = true; }
  std::optional<Progress> progress() const;
  const WorkerExit& exit() const { return exit_; }
  WorkerExit& exit() { return exit_; }
  pid_t pid() const { return pid_; }

 private:
  void discard_inputs() const;  // when the child cannot be started
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool keep_checkpoint_ = false;
  WorkerExit exit_;
};

}  // namespace wetgran::server
