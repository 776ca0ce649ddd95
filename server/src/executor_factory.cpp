#include "executor_factory.h"

#include <stdexcept>

#include "local_executor.h"
#include "log.h"
#include "store.h"

namespace wetgran::server {

std::unique_ptr<Executor> make_executor(const std::string& name, unsigned workers, const SlurmOptions& slurm,
                                        Store& store, ExecutorSink& sink) {
  if (name == "local") return std::make_unique<LocalExecutor>(workers, sink);
  if (name != "slurm") throw std::runtime_error("unknown executor '" + name + "' (allowed: local, slurm)");
  SlurmOptions o = slurm;
  if (!o.still_wanted)
    o.still_wanted = [&store](const std::string& id) {
      auto run = store.get_run(id);
      return run && (run->state == RunState::Queued || run->state == RunState::Running);
    };
  if (auto why = SlurmExecutor::check_reachable(o)) throw std::runtime_error("slurm: " + *why);
  auto ex = std::make_unique<SlurmExecutor>(std::move(o), sink);
  Log::info("slurm executor: spool " + std::filesystem::absolute(slurm.spool).string() + ", worker " +
            slurm.wgsim.string() + ", at most " + std::to_string(ex->slots()) + " runs in Slurm" +
            (slurm.partition.empty() ? "" : ", partition " + slurm.partition));
  return ex;
}

}  // namespace wetgran::server
