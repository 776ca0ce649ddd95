#include "exec/local_executor.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <exception>
#include <utility>
#include <optional>

#include "daemon/log.h"
#include "wetgran/run/run_result.h"
#include "wetgran/run/run_cost.h"
#include "exec/worker_process.h"

namespace wetgran::server {

namespace fs = std::filesystem;

LocalExecutor::LocalExecutor(std::size_t workers, LocalOptions options, ExecutorSink& sink)
    : workers_(workers), options_(std::move(options)), sink_(sink) {
  if (workers_ > 0 && options_.work_dir.empty()) throw std::invalid_argument("local executor: no work directory");
  // The worker runs in its own directory: the folder of final checkpoints must not be relative to it.
  if (!options_.final_checkpoints.empty()) options_.final_checkpoints = fs::absolute(options_.final_checkpoints);
  if (workers_ > 0) {
    // Run directories left by a daemon that was killed belong to runs the store has queued again: their
    // checkpoints stay, for those runs to continue from, and everything else goes. Only names that are run ids
    // are touched: the directory may be one the user chose. The executor does not see the store, so the
    // checkpoint of a run that is not computed again (failed for too many interruptions, cancelled or deleted
    // before it restarted) stays until the work directory is removed: a few MB at most, and never used by
    // another run (wgsim refuses a checkpoint of another run).
    fs::create_directories(options_.work_dir);
    if (!options_.final_checkpoints.empty()) fs::create_directories(options_.final_checkpoints);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(options_.work_dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() != 16 || name.find_first_not_of("0123456789abcdef") != std::string::npos) continue;
      if (!clear_run_dir_but_checkpoint(e.path())) fs::remove_all(e.path(), ec);
    }
  }
  // One watching thread per slot: enough for N runs of one thread each, the most that compute at once.
  threads_.reserve(workers_);
  for (std::size_t i = 0; i < workers_; ++i) threads_.emplace_back([this] { worker_loop(); });
}

LocalExecutor::~LocalExecutor() { shutdown(); }

bool LocalExecutor::interruption(const std::string& run_id) const {
  if (!options_.still_wanted) return false;
  try {
    return options_.still_wanted(run_id);
  } catch (const std::exception& e) {
    // The store cannot say: keep the checkpoint (at worst a file left in the work directory).
    Log::warn("run " + run_id + ": cannot tell whether the run is still wanted (" + e.what() + ")");
    return true;
  }
}

std::string LocalExecutor::without_internal_paths(std::string text) const {
  for (const auto& [dir, name] : {std::pair{options_.work_dir.string(), "<work-dir>"},
                                  std::pair{options_.final_checkpoints.string(), "<final-checkpoints>"}}) {
    if (dir.empty()) continue;
    for (std::size_t at = text.find(dir); at != std::string::npos; at = text.find(dir, at + std::strlen(name)))
      text.replace(at, dir.size(), name);
  }
  return text;
}

double LocalExecutor::cpu_limit_seconds(const RunSpec& spec) const {
  return std::max(options_.cpu_min_seconds, options_.cpu_factor * estimate_cost(spec).cpu_seconds);
}

std::size_t LocalExecutor::slots_of(const RunSpec& spec) const {
  return static_cast<std::size_t>(std::max(1, spec.threads));
}

std::optional<int> LocalExecutor::max_threads() const {
  // No workers (queue only): nothing is computed here, so nothing is refused for its threads either.
  if (workers_ == 0) return std::nullopt;
  return static_cast<int>(workers_);
}

bool LocalExecutor::submit(ExecutorJob job) {
  {
    std::lock_guard<std::mutex> g(mu_);
    const std::size_t need = slots_of(job.spec);
    if (stopping_ || used_ + need > workers_) return false;
    used_ += need;
    pending_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

void LocalExecutor::shutdown() {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void LocalExecutor::worker_loop() {
  for (;;) {
    ExecutorJob job;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait(lk, [&] { return !pending_.empty() || stopping_; });
      if (pending_.empty()) return;  // stopping, nothing left
      job = std::move(pending_.front());
      pending_.pop_front();
    }
    ExecutorOutcome outcome = execute(job);
    {
      // The slots are free before the sink hears of it, so the scheduler can refill them at once.
      std::lock_guard<std::mutex> g(mu_);
      used_ -= slots_of(job.spec);
    }
    sink_.on_finished(job.run_id, std::move(outcome));
  }
}

LocalExecutor::WorkerWatch LocalExecutor::watch(WorkerProcess& worker, const ExecutorJob& job,
                                                std::chrono::steady_clock::time_point wall0,
                                                std::chrono::duration<double> wall_limit) {
  using clock = std::chrono::steady_clock;
  WorkerWatch w;
  std::optional<clock::time_point> interrupted;  // when the worker got SIGTERM
  for (int tick = 0; !worker.wait(std::chrono::milliseconds(50)); ++tick) {
    if (interrupted) {
      if (clock::now() - *interrupted > kWorkerStopGrace) worker.kill();
    } else if (job.stop && job.stop->load()) {
      if (interruption(job.run_id)) {
        interrupted = clock::now();
        worker.keep_checkpoint();
        worker.terminate();
      } else {
        worker.kill();
      }
    } else if (clock::now() - wall0 > wall_limit) {
      w.over_wall = true;
      worker.kill();
    } else if (tick % 5 == 4) {
      if (auto p = worker.progress()) sink_.on_progress(job.run_id, *p);
    }
  }
  w.interrupted = interrupted.has_value();
  return w;
}

void LocalExecutor::read_outcome(WorkerProcess& worker, const ExecutorJob& job, const WorkerLimits& limits,
                                 const WorkerWatch& w, std::chrono::duration<double> wall_limit,
                                 const WorkerExtension& extension, ExecutorOutcome& out) const {
  out = outcome_of(worker.exit(), limits);
  const bool cancelled =
      out.has_result && out.result.value("status", std::string()) == to_string(RunStatus::Cancelled);
  if (cancelled && !w.interrupted && !worker.exit().killed_by_us) {
    // A SIGTERM the daemon did not send (an administrator, a system tool): the worker wrote its checkpoint
    // and a result "cancelled". The run is queued again and continues from that checkpoint.
    worker.keep_checkpoint();
    out.stopped_from_outside = true;
  }
  if (w.over_wall) {
    out.has_result = false;
    out.error = "exceeded the wall-clock limit of " + std::to_string(static_cast<long>(wall_limit.count())) +
                " s (the worker neither finished nor used its CPU time)";
  }
  Log::debug("run " + job.run_id + ": worker used " + std::to_string(worker.exit().cpu_seconds) + " s CPU");
  if (w.interrupted)
    Log::info("run " + job.run_id + ": worker interrupted" +
              (fs::exists(options_.work_dir / job.run_id / kCheckpointFileName) ? ", its checkpoint kept"
                                                                                 : " before its first checkpoint"));
  drop_final_checkpoint_unless_ok(out, extension);
}

ExecutorOutcome LocalExecutor::execute(const ExecutorJob& job) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  const WorkerLimits limits{options_.memory_bytes, cpu_limit_seconds(job.spec)};
  // A child that neither ends nor uses CPU (blocked) is stopped at twice its CPU-time limit plus a minute.
  const auto wall_limit = std::chrono::duration<double>(2 * limits.cpu_seconds + 60);
  ExecutorOutcome out;
  if (job.stop && job.stop->load()) {
    // Stopped before its worker started (cancelled, or the daemon is shutting down): nothing to stop or keep.
    out.has_result = true;
    out.result = {{"status", to_string(RunStatus::Cancelled)}};
    return out;
  }
  const WorkerExtension extension = worker_extension(options_.final_checkpoints, job);
  std::optional<WorkerProcess> started;
  try {
    started.emplace(options_.wgsim, options_.work_dir / job.run_id, to_json(job.spec), limits,
                    options_.checkpoint_every_seconds, extension);
  } catch (const WorkerStartError& e) {
    out.worker_fault = e.reason();
    out.error = e.what();
  } catch (const std::exception& e) {
    out.worker_fault = "a worker cannot be started";
    out.error = e.what();
  }
  if (!started) {
    out.wall_seconds = std::chrono::duration<double>(clock::now() - wall0).count();
    return out;
  }
  try {
    const WorkerWatch w = watch(*started, job, wall0, wall_limit);
    read_outcome(*started, job, limits, w, wall_limit, extension, out);
  } catch (const std::exception& e) {
    out.has_result = false;
    out.error = std::string("cannot run the worker: ") + e.what();
  }
  started.reset();  // the directory goes (or only its checkpoint stays) before the outcome is reported
  if (out.worker_fault.empty()) out.error = without_internal_paths(out.error);  // it may reach API clients
  out.wall_seconds = std::chrono::duration<double>(clock::now() - wall0).count();
  return out;
}

}  // namespace wetgran::server
