#include "engine/block_team.h"

#include <pthread.h>
#include <time.h>

#include <stdexcept>
#include <string>

namespace wetgran::engine {

BlockTeam::BlockTeam(int threads)
    : threads_(threads), meet_(threads < 1 ? 1 : threads), errors_(threads < 1 ? 1 : threads) {
  if (threads < 1) throw std::invalid_argument("BlockTeam: threads " + std::to_string(threads) + " must be >= 1");
  workers_.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

BlockTeam::~BlockTeam() {
  if (workers_.empty()) return;
  quit_ = true;
  meet_.arrive_and_wait();  // the start meeting the workers wait at
  for (auto& w : workers_) w.join();
}

void BlockTeam::work(int thread) {
  for (;;) {
    meet_.arrive_and_wait();  // a task (or quit) was set
    if (quit_) return;
    take_part(thread);
  }
}

void BlockTeam::take_part(int thread) {
  // Read once, at the start: after the last meeting of this task the caller may already set the next one.
  const Task& task = *task_;
  const int phases = phases_;
  for (int phase = 0; phase < phases; ++phase) {
    // After a failure on any thread the team only meets: the later phases would read what the failed one
    // did not finish.
    if (!failed_.load(std::memory_order_relaxed)) {
      try {
        task(thread, phase);
      } catch (...) {
        errors_[thread] = std::current_exception();
        failed_.store(true, std::memory_order_relaxed);
      }
    }
    meet_.arrive_and_wait();
  }
}

void BlockTeam::run(int phases, const Task& task) {
  if (workers_.empty()) {
    for (int phase = 0; phase < phases; ++phase) task(0, phase);
    return;
  }
  task_ = &task;
  phases_ = phases;
  failed_.store(false, std::memory_order_relaxed);
  for (auto& e : errors_) e = nullptr;
  meet_.arrive_and_wait();  // start
  take_part(0);
  task_ = nullptr;
  for (const auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

double BlockTeam::worker_cpu_seconds() const {
  double s = 0;
  for (auto& w : workers_) {
    clockid_t id;
    timespec ts{};
    // std::thread::native_handle is non-const; the handle itself is not changed by reading its clock.
    if (pthread_getcpuclockid(const_cast<std::thread&>(w).native_handle(), &id) == 0 && clock_gettime(id, &ts) == 0)
      s += static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return s;
}

}  // namespace wetgran::engine
