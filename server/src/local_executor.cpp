#include "local_executor.h"

#include <time.h>

#include <chrono>
#include <exception>

#include "log.h"
#include "wetgran/run_result.h"

namespace wetgran::server {
namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

LocalExecutor::LocalExecutor(std::size_t workers, ExecutorSink& sink) : workers_(workers), sink_(sink) {
  threads_.reserve(workers_);
  for (std::size_t i = 0; i < workers_; ++i) threads_.emplace_back([this] { worker_loop(); });
}

LocalExecutor::~LocalExecutor() { shutdown(); }

bool LocalExecutor::submit(ExecutorJob job) {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (stopping_ || pending_.size() + busy_ >= workers_) return false;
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
      ++busy_;
    }
    ExecutorOutcome outcome = execute(job);
    {
      // The slot is free before the sink hears of it, so the scheduler can refill it at once.
      std::lock_guard<std::mutex> g(mu_);
      --busy_;
    }
    sink_.on_finished(job.run_id, std::move(outcome));
  }
}

ExecutorOutcome LocalExecutor::execute(const ExecutorJob& job) {
  ExecutorOutcome out;
  const double cpu0 = thread_cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  try {
    RunControl control;
    control.stop = job.stop.get();
    control.on_progress = [&](const Progress& p) { sink_.on_progress(job.run_id, p); };
    RunResult result = run_simulation(job.spec, control);
    out.result = to_json(result);
    out.has_result = true;
  } catch (const ValidationError& e) {
    out.error = std::string("invalid parameters: ") + e.what();
  } catch (const std::exception& e) {
    out.error = std::string("engine error: ") + e.what();
  } catch (...) {
    out.error = "engine error: unknown exception";
  }
  out.cpu_seconds = thread_cpu_seconds() - cpu0;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace wetgran::server
