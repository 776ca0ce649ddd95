// Chooses the executor named by --executor. "local" is the in-process thread pool; "slurm" (issue 8)
// is to be added here, next to it, implementing the same Executor interface.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "executor.h"

namespace wetgran::server {

struct ExecutorConfig {
  std::string name = "local";
  unsigned workers = 1;  // jobs at once
};

// Throws std::invalid_argument naming the allowed executors.
std::unique_ptr<Executor> make_executor(const ExecutorConfig& config, ExecutorSink& sink);

}  // namespace wetgran::server
