// The executor named by --executor: "local" (worker threads) or "slurm" (sbatch job arrays).
#pragma once

#include <memory>
#include <string>

#include "executor.h"
#include "slurm_executor.h"

namespace CLI {
class App;
}

namespace wetgran::server {

class Store;

// Throws std::runtime_error (message for the log) when the executor cannot be used (unknown name,
// Slurm not reachable, spool not writable).
std::unique_ptr<Executor> make_executor(const std::string& name, unsigned workers, const SlurmOptions& slurm,
                                        Store& store, ExecutorSink& sink);

}  // namespace wetgran::server
