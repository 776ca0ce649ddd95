#include "exec/run_queue.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "daemon/log.h"
#include "wetgran/run/run_cost.h"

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
    const auto until = backoff_.active() ? backoff_.next_at() : Backoff::Clock::now() + kDispatchPoll;
    cv_.wait_until(lk, until, [&] { return wake_ || stopping_; });
    if (stopping_) break;
    wake_ = false;
    // Woken early while writes still fail: wait out the back-off. A write that succeeded meanwhile
    // (an API request) has ended the failing episode, and the attempt is made at once.
    if (backoff_.active() && Backoff::Clock::now() < backoff_.next_at() && store_.write_state().failing) continue;
    bool ok = retry_waiting(lk);
    if (ok) ok = claim_runs();
    if (ok && store_.write_state().failing) ok = check_store(lk);  // nothing else wrote: does the store take writes?
    if (ok) {
      backoff_.reset();
    } else {
      backoff_.failed();
      Log::debug("store writes failing: next attempt in " +
                 std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(backoff_.delay()).count()) +
                 " ms");
    }
  }
}

bool RunQueue::claim_runs() {
  // Workers cannot start: nothing is claimed until the back-off says (then one round of claims tries again).
  if (worker_backoff_.active() && Backoff::Clock::now() < worker_backoff_.next_at()) return waiting_.empty();
  while (!stopping_ && waiting_.empty() && used_slots_locked() < executor_->slots()) {
    try {
      if (!dispatch_one()) break;  // with mu_ held: a cancel cannot slip between claim and stop flag
    } catch (const StoreError& e) {
      if (!e.storage_fault()) Log::error(std::string("dispatch failed: ") + e.what());
      return false;  // a storage fault is logged once per episode by the store
    } catch (const std::exception& e) {
      Log::error(std::string("dispatch failed: ") + e.what());
      return false;
    }
  }
  return waiting_.empty();
}

std::size_t RunQueue::used_slots_locked() const {
  std::size_t used = 0;
  for (const auto& [id, entry] : live_) used += entry.slots;
  return used;
}

bool RunQueue::dispatch_one() {
  const std::size_t total = executor_->slots();
  const std::size_t free = total - std::min(total, used_slots_locked());
  std::size_t need = 1;
  // The claimed run's parameters, read once by the decision (or why they cannot be read: the run fails below).
  std::optional<RunSpec> spec;
  std::string invalid;
  auto row = store_.runs().claim_next_if([&](const RunRow& r) {
    RunSpec s;
    try {
      s = run_spec_from_json(r.params);
    } catch (const std::exception& e) {
      need = 1;
      invalid = e.what();
      return ClaimDecision::Claim;
    }
    need = executor_->slots_of(s);
    if (need > total) {
      if (too_wide_.insert(r.id).second)
        Log::warn("run " + r.id + " needs " + std::to_string(need) + " worker slots (its threads), more than the " +
                  std::to_string(total) + " of this daemon (--workers): it stays queued for a daemon with more");
      return ClaimDecision::Skip;
    }
    if (need > free) return ClaimDecision::Wait;
    spec = std::move(s);
    return ClaimDecision::Claim;
  });
  if (!row) return false;
  RunOutcome not_started;
  not_started.kind = RunOutcome::Kind::Unclaimed;
  if (live_.count(row->id) || waiting_.count(row->id)) {
    // Cancelled and queued again while its previous computation is still stopping: wait for that one.
    settle_claim(row->id, std::move(not_started));
    return false;
  }
  if (!spec) {
    RunOutcome failed;
    failed.kind = RunOutcome::Kind::Failed;
    failed.error = "stored parameters are invalid: " + invalid;
    settle_claim(row->id, std::move(failed));
    return true;
  }
  const Live entry = live_entry(*spec, need);
  ExecutorJob job{row->id, *spec, entry.stop, std::nullopt};
  if (row->parent) job.parent = parent_of(*row);
  live_.emplace(row->id, entry);
  if (!executor_->submit(std::move(job))) {
    live_.erase(row->id);
    settle_claim(row->id, std::move(not_started));
    return false;
  }
  Log::info("run " + row->id + " queued -> running (attempt " + std::to_string(row->attempts) + ", priority " +
            std::to_string(row->priority) + (need > 1 ? ", " + std::to_string(need) + " slots" : std::string()) + ")");
  return true;
}

RunQueue::Live RunQueue::live_entry(const RunSpec& spec, std::size_t slots) const {
  Live entry;
  entry.stop = std::make_shared<std::atomic<bool>>(false);
  entry.slots = slots;
  entry.started = std::chrono::steady_clock::now();
  entry.estimated_seconds = estimate_cost(spec).cpu_seconds;
  entry.probe = worker_backoff_.active();
  return entry;
}

std::optional<ParentRun> RunQueue::parent_of(const RunRow& row) {
  // The parent's parameters are stored and valid (its run was extended from them); without them the run
  // simply starts from step 0.
  try {
    if (auto parent = store_.runs().get_run(*row.parent))
      return ParentRun{parent->id, run_spec_from_json(parent->params)};
  } catch (const std::exception& e) {
    Log::warn("run " + row.id + ": its parent " + *row.parent + " cannot be read (" + e.what() +
              "); it runs from step 0");
  }
  return std::nullopt;
}

void RunQueue::settle_claim(const std::string& run_id, RunOutcome outcome) {
  auto w = std::make_shared<Waiting>();
  w->outcome = std::move(outcome);
  if (!try_record(run_id, *w)) waiting_[run_id] = std::move(w);
}

bool RunQueue::try_record(const std::string& run_id, Waiting& w) {
  std::string error;
  try {
    record_outcome(store_, run_id, w.outcome);
    if (w.tries > 0)
      Log::info("run " + run_id + ": its outcome (" + to_string(w.outcome.kind) + ") was stored after " +
                std::to_string(w.tries) + " failed attempts");
    return true;
  } catch (const StoreError& e) {
    if (e.storage_fault()) {
      if (w.tries++ == 0)
        Log::warn("run " + run_id + ": its outcome (" + to_string(w.outcome.kind) + ") cannot be stored (" +
                  store_fault_reason(e.kind()) + "); kept in memory until the store can be written");
      return false;
    }
    error = e.what();
  } catch (const std::exception& e) {
    error = e.what();
  }
  ++w.tries;
  Log::error("run " + run_id + ": cannot store its outcome (" + to_string(w.outcome.kind) + "): " + error);
  if (++w.internal_fails < kOutcomeInternalTries) return false;
  if (w.outcome.kind == RunOutcome::Kind::Done) {
    w.outcome.kind = RunOutcome::Kind::Failed;
    w.outcome.completion.reset();
    w.outcome.error = "the result could not be stored (internal error; see the daemon's log)";
    w.internal_fails = 0;
    return false;
  }
  Log::error("run " + run_id + ": outcome given up; the store says running until the next start queues it again");
  return true;
}

bool RunQueue::retry_waiting(std::unique_lock<std::mutex>& lk) {
  if (waiting_.empty()) return true;
  const std::vector<std::pair<std::string, std::shared_ptr<Waiting>>> due(waiting_.begin(), waiting_.end());
  lk.unlock();  // the Waiting entries are touched by this thread only
  std::vector<std::pair<std::string, std::shared_ptr<Waiting>>> recorded;
  for (const auto& [id, w] : due)
    if (try_record(id, *w)) recorded.emplace_back(id, w);
  lk.lock();
  for (const auto& [id, w] : recorded)
    if (auto it = waiting_.find(id); it != waiting_.end() && it->second == w) waiting_.erase(it);
  return waiting_.empty();
}

bool RunQueue::check_store(std::unique_lock<std::mutex>& lk) {
  lk.unlock();
  bool ok = false;
  try {
    store_.check_writable();
    ok = true;
  } catch (const StoreError& e) {
    if (!e.storage_fault()) Log::error(std::string("store check failed: ") + e.what());
  } catch (const std::exception& e) {
    Log::error(std::string("store check failed: ") + e.what());
  }
  lk.lock();
  return ok;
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
  if (it == live_.end()) {
    if (!waiting_.count(run_id)) return std::nullopt;
    LiveStatus s;
    s.progress = 1;
    s.storing = true;
    return s;
  }
  LiveStatus s;
  s.progress = std::clamp(it->second.progress, 0.0, 1.0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started).count();
  // The first 2 % (and the set-up before it, which progress does not count) say little about the rest.
  constexpr double kProgressTrusted = 0.02;
  if (s.progress >= kProgressTrusted)
    s.eta_seconds = elapsed * (1.0 - s.progress) / s.progress;
  else if (!it->second.waiting)
    s.eta_seconds = std::max(0.0, it->second.estimated_seconds - elapsed);
  s.waiting = it->second.waiting;
  s.waiting_reason = it->second.waiting_reason;
  return s;
}

std::size_t RunQueue::running() const {
  std::lock_guard<std::mutex> g(mu_);
  return live_.size();
}

std::size_t RunQueue::slots_in_use() const {
  std::lock_guard<std::mutex> g(mu_);
  return used_slots_locked();
}

std::size_t RunQueue::outcomes_waiting() const {
  std::lock_guard<std::mutex> g(mu_);
  return waiting_.size();
}

void RunQueue::on_progress(const std::string& run_id, const Progress& progress) {
  std::lock_guard<std::mutex> g(mu_);
  auto it = live_.find(run_id);
  if (it == live_.end()) return;
  worker_started_locked(it->second);
  if (std::isfinite(progress.fraction)) it->second.progress = progress.fraction;
}

void RunQueue::worker_fault_locked(const ExecutorOutcome& outcome) {
  worker_health_.failed(outcome.worker_fault, outcome.error);
  // The runs claimed in one round fail together: they count as one failure of the back-off.
  const auto now = Backoff::Clock::now();
  if (!worker_backoff_.active() || now >= worker_backoff_.next_at()) worker_backoff_.failed(now);
}

void RunQueue::worker_started_locked(Live& entry) {
  if (!entry.probe) return;
  entry.probe = false;
  worker_backoff_.reset();
  worker_health_.succeeded();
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
    auto it = live_.find(run_id);
    if (it != live_.end()) by_user = it->second.cancelled_by_user;
    shutting_down = stopping_;
    if (!outcome.worker_fault.empty()) worker_fault_locked(outcome);
    else if (it != live_.end()) worker_started_locked(it->second);
  }
  auto w = std::make_shared<Waiting>();
  w->outcome = make_run_outcome(run_id, std::move(outcome), by_user, shutting_down);
  const bool recorded = try_record(run_id, *w);
  {
    std::lock_guard<std::mutex> g(mu_);
    live_.erase(run_id);
    if (!recorded) waiting_[run_id] = std::move(w);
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
  std::unique_lock<std::mutex> lk(mu_);
  if (!retry_waiting(lk))
    Log::warn(std::to_string(waiting_.size()) + " runs' outcomes could not be stored: the store says running, "
              "and the next start queues them again");
}

}  // namespace wetgran::server
