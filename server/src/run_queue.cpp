#include "run_queue.h"

#include <algorithm>
#include <cmath>

#include "ingest.h"
#include "log.h"

namespace wetgran::server {

RunQueue::RunQueue(Store& store) : store_(store) {}

RunQueue::~RunQueue() {
  // The executor may already be gone (it is owned elsewhere): only stop our own thread here.
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (dispatcher_.joinable()) dispatcher_.join();
}

void RunQueue::start() {
  if (!executor_ || executor_->slots() == 0) {
    Log::info("no workers: runs are queued but not executed");
    return;
  }
  dispatcher_ = std::thread([this] { dispatch_loop(); });
}

void RunQueue::notify() {
  {
    std::lock_guard<std::mutex> g(mu_);
    wake_ = true;
  }
  cv_.notify_all();
}

void RunQueue::dispatch_loop() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stopping_) {
    cv_.wait_for(lk, std::chrono::seconds(1), [&] { return wake_ || stopping_; });
    wake_ = false;
    while (!stopping_ && live_.size() < executor_->slots()) {
      bool claimed = false;
      try {
        claimed = dispatch_one();  // with mu_ held: a cancel cannot slip between claim and stop flag
      } catch (const std::exception& e) {
        Log::error(std::string("dispatch failed: ") + e.what());
      }
      if (!claimed) break;
    }
  }
}

bool RunQueue::dispatch_one() {
  auto row = store_.claim_next();
  if (!row) return false;
  if (live_.count(row->id)) {
    // Cancelled and queued again while its previous computation is still stopping: wait for that one.
    store_.requeue(row->id);
    return false;
  }
  RunSpec spec;
  try {
    spec = run_spec_from_json(row->params);
  } catch (const std::exception& e) {
    store_.fail(row->id, std::string("stored parameters are invalid: ") + e.what(), 0, 0);
    Log::warn("run " + row->id + " running -> failed (invalid stored parameters)");
    return true;
  }
  Live entry;
  entry.stop = std::make_shared<std::atomic<bool>>(false);
  entry.started = std::chrono::steady_clock::now();
  ExecutorJob job{row->id, spec, entry.stop};
  live_.emplace(row->id, entry);
  if (!executor_->submit(std::move(job))) {
    live_.erase(row->id);
    store_.requeue(row->id);
    return false;
  }
  Log::info("run " + row->id + " queued -> running (attempt " + std::to_string(row->attempts) + ", priority " +
            std::to_string(row->priority) + ")");
  return true;
}

void RunQueue::stop_run(const std::string& run_id) {
  std::lock_guard<std::mutex> g(mu_);
  if (auto it = live_.find(run_id); it != live_.end()) {
    it->second.cancelled_by_user = true;
    it->second.stop->store(true);
  }
}

std::optional<LiveStatus> RunQueue::live(const std::string& run_id) const {
  std::lock_guard<std::mutex> g(mu_);
  auto it = live_.find(run_id);
  if (it == live_.end()) return std::nullopt;
  LiveStatus s;
  s.progress = std::clamp(it->second.progress, 0.0, 1.0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started).count();
  if (s.progress > 0) s.eta_seconds = elapsed * (1.0 - s.progress) / s.progress;
  s.waiting = it->second.waiting;
  s.waiting_reason = it->second.waiting_reason;
  return s;
}

std::size_t RunQueue::running() const {
  std::lock_guard<std::mutex> g(mu_);
  return live_.size();
}

void RunQueue::on_progress(const std::string& run_id, const Progress& progress) {
  std::lock_guard<std::mutex> g(mu_);
  if (auto it = live_.find(run_id); it != live_.end() && std::isfinite(progress.fraction))
    it->second.progress = progress.fraction;
}

void RunQueue::on_waiting(const std::string& run_id, bool waiting, const std::string& reason) {
  std::lock_guard<std::mutex> g(mu_);
  auto it = live_.find(run_id);
  if (it == live_.end()) return;
  if (it->second.waiting && !waiting) it->second.started = std::chrono::steady_clock::now();  // ETA from the start
  it->second.waiting = waiting;
  it->second.waiting_reason = waiting ? reason : std::string();
}

void RunQueue::on_finished(const std::string& run_id, ExecutorOutcome outcome) {
  bool by_user = false, shutting_down = false;
  {
    std::lock_guard<std::mutex> g(mu_);
    if (auto it = live_.find(run_id); it != live_.end()) by_user = it->second.cancelled_by_user;
    shutting_down = stopping_;
  }
  try {
    if (!outcome.has_result) {
      if (shutting_down && !by_user) {
        store_.requeue(run_id);
        Log::info("run " + run_id + " running -> queued (interrupted by shutdown)");
      } else if (store_.fail(run_id, outcome.error, outcome.cpu_seconds, outcome.wall_seconds)) {
        Log::warn("run " + run_id + " running -> failed: " + outcome.error);
      }
    } else {
      const std::string status = outcome.result.value("status", std::string("failed"));
      double cpu = outcome.cpu_seconds;
      if (auto it = outcome.result.find("cpu_seconds"); it != outcome.result.end() && it->is_number() &&
                                                         it->get<double>() > 0)
        cpu = it->get<double>();
      if (status == "ok") {
        Completion c = make_completion(std::move(outcome.result), run_id, cpu, outcome.wall_seconds);
        if (store_.complete(run_id, c))
          Log::info("run " + run_id + " running -> done (" + std::to_string(outcome.wall_seconds) + " s wall)");
        else
          Log::info("run " + run_id + " finished after it was cancelled; result discarded");
      } else if (status == "cancelled") {
        if (by_user) {
          Log::info("run " + run_id + " computation stopped (cancelled)");
        } else if (store_.requeue(run_id)) {
          Log::info("run " + run_id + " running -> queued (interrupted by shutdown)");
        }
      } else {
        std::string reason = outcome.result.value("error", std::string());
        if (reason.empty()) reason = "engine reported status '" + status + "'";
        if (store_.fail(run_id, reason, cpu, outcome.wall_seconds))
          Log::warn("run " + run_id + " running -> failed: " + reason);
      }
    }
  } catch (const std::exception& e) {
    Log::error("run " + run_id + ": cannot store outcome: " + e.what());
  }
  {
    std::lock_guard<std::mutex> g(mu_);
    live_.erase(run_id);
    wake_ = true;
  }
  cv_.notify_all();
}

void RunQueue::begin_shutdown() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
    for (auto& [id, entry] : live_) entry.stop->store(true);
  }
  cv_.notify_all();
}

void RunQueue::shutdown() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
    for (auto& [id, entry] : live_) entry.stop->store(true);
  }
  cv_.notify_all();
  if (dispatcher_.joinable()) dispatcher_.join();
  if (executor_) executor_->shutdown();  // waits for every job to report (interrupted ones are requeued)
}

}  // namespace wetgran::server
