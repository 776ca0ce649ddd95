// Chooses the executor named by --executor: "local" runs worker processes on this machine, "slurm" submits
// runs as Slurm job arrays (slurm_executor.h). Both implement the same Executor interface.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "exec/executor.h"
#include "exec/local_executor.h"
#include "exec/slurm_executor.h"

namespace wetgran::server {

struct ExecutorConfig {
  std::string name = "local";
  unsigned workers = 1;  // jobs at once (local)
  LocalOptions local;    // with name "local"
  SlurmOptions slurm;    // with name "slurm"
  // Is the run still queued or running in the store? (A stopped run the store still wants is interrupted,
  // not cancelled: local workers keep its checkpoint, Slurm jobs are not cancelled; Slurm also cleans up
  // orphaned spool directories by it.) Overrides local.still_wanted and slurm.still_wanted when set.
  std::function<bool(const std::string& run_id)> still_wanted;
};

// Throws std::invalid_argument naming the allowed executors, std::runtime_error when Slurm is not
// reachable.
std::unique_ptr<Executor> make_executor(const ExecutorConfig& config, ExecutorSink& sink);

}  // namespace wetgran::server
