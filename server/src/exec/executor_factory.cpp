#include "exec/executor_factory.h"

#include "exec/local_executor.h"
#include "daemon/log.h"
#include "exec/worker_program.h"

namespace wetgran::server {

std::unique_ptr<Executor> make_executor(const ExecutorConfig& config, ExecutorSink& sink) {
  if (config.name == "local") {
    LocalOptions o = config.local;
    if (config.still_wanted) o.still_wanted = config.still_wanted;
    // Checked once here, so that a daemon with a wrong --wgsim does not start at all (a worker program that goes
    // away later is a worker fault: the runs wait for it).
    if (config.workers > 0)
      if (auto why = worker_program_problem(o.wgsim)) throw std::invalid_argument("--wgsim: " + *why);
    return std::make_unique<LocalExecutor>(config.workers, o, sink);
  }
  if (config.name != "slurm")
    throw std::invalid_argument("executor '" + config.name + "' is not available (allowed: local, slurm)");
  SlurmOptions o = config.slurm;
  if (config.still_wanted) o.still_wanted = config.still_wanted;
  if (auto why = SlurmExecutor::check_reachable(o)) throw std::runtime_error("slurm: " + *why);
  auto ex = std::make_unique<SlurmExecutor>(o, sink);
  Log::info("slurm executor: spool " + std::filesystem::absolute(o.spool).string() + ", worker " + o.wgsim.string() +
            ", at most " + std::to_string(ex->slots()) + " runs in Slurm" +
            (o.partition.empty() ? "" : ", partition " + o.partition));
  return ex;
}

}  // namespace wetgran::server
