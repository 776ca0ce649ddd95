// CheckpointSchedule: at which step boundaries a run hands out a checkpoint (RunControl, wetgran/engine.h):
// at every step that is a multiple of every_steps, and once every_cpu_seconds of the run's CPU time (of all
// its threads, as `cpu_clock` reads it) have passed since the schedule started or since the last checkpoint.
// Reading a thread's CPU clock is a system call (about 1.5 us on a VM: several percent of a small system's
// step), reading the steady clock is not. The CPU time of `threads` threads grows no faster than `threads`
// times the wall time, so the CPU clock is read only once enough wall time has passed for the interval to be
// possibly reached.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <utility>

#include "wetgran/support/cpu_clock.h"

namespace wetgran::engine {

class CheckpointSchedule {
 public:
  // 0 (or less) turns a trigger off.
  CheckpointSchedule(double every_cpu_seconds, std::int64_t every_steps,
                     std::function<double()> cpu_clock = support::thread_cpu_seconds, int threads = 1)
      : every_cpu_(every_cpu_seconds), every_steps_(every_steps), cpu_clock_(std::move(cpu_clock)),
        threads_(threads < 1 ? 1 : threads) {
    restart();
  }

  // Whether a checkpoint is due at the end of step n.
  bool due(std::int64_t n) {
    if (every_steps_ > 0 && n % every_steps_ == 0) return true;
    if (!(every_cpu_ > 0)) return false;
    const Clock::time_point now = Clock::now();
    if (now < next_look_) return false;
    const double left = cpu_from_ + every_cpu_ - cpu_clock_();
    if (left <= 0) return true;
    next_look_ = now + after(left / threads_);
    return false;
  }
  // A checkpoint was handed out: the CPU interval starts again.
  void restart() {
    if (!(every_cpu_ > 0)) return;
    cpu_from_ = cpu_clock_();
    next_look_ = Clock::now() + after(every_cpu_ / threads_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static Clock::duration after(double seconds) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  double every_cpu_;
  std::int64_t every_steps_;
  std::function<double()> cpu_clock_;
  int threads_;
  double cpu_from_ = 0;
  Clock::time_point next_look_{};
};

}  // namespace wetgran::engine
