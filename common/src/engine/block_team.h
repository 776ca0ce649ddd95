// BlockTeam: the threads of one run (RunSpec::threads). The calling thread is thread 0, and threads - 1
// workers are started once, with the team, and wait, blocked, between the team's tasks: a step hands them
// its phases, and the team meets between phases and at the end of each task (TeamBarrier, which spins for a
// while and then sleeps in the kernel, so an oversubscribed machine is not kept busy by waiting threads).
// The team knows nothing of disks; Dynamics (dynamics.h) gives each thread its blocks (block_partition.h).
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

#include "engine/team_barrier.h"

namespace wetgran::engine {

class BlockTeam {
 public:
  // task(thread, phase): what each thread does in a phase.
  using Task = std::function<void(int thread, int phase)>;

  // threads >= 1; with 1 there are no workers and run() calls the task on the caller.
  explicit BlockTeam(int threads);
  // Stops the workers and joins them.
  ~BlockTeam();
  BlockTeam(const BlockTeam&) = delete;
  BlockTeam& operator=(const BlockTeam&) = delete;

  int size() const { return threads_; }
  // Runs task(t, 0) on every thread t, then, once all have finished it, task(t, 1), ... up to phases - 1,
  // and returns when every thread has finished the last phase. An exception thrown by the task on any
  // thread ends the task for the whole team after the phase it was thrown in (the later phases are not
  // run) and is rethrown here: the one of the lowest thread.
  void run(int phases, const Task& task);
  // CPU seconds (CLOCK_THREAD_CPUTIME_ID of each worker, read from here through its pthread CPU clock) used
  // by the workers since they started; the caller's own CPU time is not included.
  double worker_cpu_seconds() const;

 private:
  void work(int thread);
  // One thread's part of the current task: every phase with a meeting after each.
  void take_part(int thread);

  int threads_;
  TeamBarrier meet_;
  // The current task, set by run() before the start meeting (the barrier orders it before the workers read it).
  const Task* task_ = nullptr;
  int phases_ = 0;
  bool quit_ = false;
  std::atomic<bool> failed_{false};
  std::vector<std::exception_ptr> errors_;  // per thread, of the current task
  std::vector<std::thread> workers_;        // threads 1 .. threads - 1
};

}  // namespace wetgran::engine
