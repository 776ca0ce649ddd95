// TeamBarrier: the meeting of a BlockTeam's threads (block_team.h). The last of the n threads to arrive
// releases the others. A thread that waits first spins, re-reading one atomic, for up to kSpinTime, and only
// then sleeps in the kernel (std::atomic::wait, a futex on Linux): a step's phases on two threads end within
// tens of microseconds of each other, and waking a sleeping thread costs about as much on a VM (docs/engine.md,
// Threads), so the spin keeps that latency out of the step; a thread that waits longer (the run between
// steps, a machine with more threads than cores) sleeps and leaves the core to others.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

namespace wetgran::engine {

class TeamBarrier {
 public:
  // How long a waiting thread spins before it sleeps.
  static constexpr std::chrono::microseconds kSpinTime{200};

  explicit TeamBarrier(int threads) : threads_(threads) {}

  // Returns once all threads have arrived at this meeting; what each did before it happens before what any
  // does after it.
  void arrive_and_wait() {
    const unsigned meeting = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);  // ordered before the release below
      generation_.fetch_add(1, std::memory_order_acq_rel);
      generation_.notify_all();
      return;
    }
    // Every 64 spins the thread also yields its core: should the threads it waits for share that core (a
    // machine with more runnable threads than cores), they run now instead of after the spin.
    const auto start = std::chrono::steady_clock::now();
    for (int k = 1;; ++k) {
      if (generation_.load(std::memory_order_acquire) != meeting) return;
      pause();
      if (k % 64 == 0) {
        if (std::chrono::steady_clock::now() - start >= kSpinTime) break;
        std::this_thread::yield();
      }
    }
    while (generation_.load(std::memory_order_acquire) == meeting)
      generation_.wait(meeting, std::memory_order_acquire);
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  const int threads_;
  std::atomic<int> arrived_{0};
  std::atomic<unsigned> generation_{0};
};

}  // namespace wetgran::engine
