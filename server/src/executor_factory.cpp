#include "executor_factory.h"

#include "local_executor.h"

namespace wetgran::server {

std::unique_ptr<Executor> make_executor(const ExecutorConfig& config, ExecutorSink& sink) {
  if (config.name == "local") return std::make_unique<LocalExecutor>(config.workers, sink);
  throw std::invalid_argument("executor '" + config.name + "' is not available in this build (allowed: local)");
}

}  // namespace wetgran::server
