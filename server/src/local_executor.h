// LocalExecutor: N worker threads running the engine in-process (wetgran::run_simulation).
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "executor.h"

namespace wetgran::server {

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(std::size_t workers, ExecutorSink& sink);
  ~LocalExecutor() override;

  std::string name() const override { return "local"; }
  std::size_t slots() const override { return workers_; }
  bool submit(ExecutorJob job) override;
  void shutdown() override;

 private:
  void worker_loop();
  ExecutorOutcome execute(const ExecutorJob& job);

  std::size_t workers_;
  ExecutorSink& sink_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<ExecutorJob> pending_;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace wetgran::server
