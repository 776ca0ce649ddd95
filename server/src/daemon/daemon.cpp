#include "daemon/daemon.h"

#include <csignal>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "daemon/analysis_pool.h"
#include "api/api.h"
#include "api/api_support.h"
#include "http/http_listener.h"
#include "exec/executor_factory.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "studies/study_manager.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/support/fnv1a.h"

namespace wetgran::server {

namespace {

// Local workers write their files in the temporary directory, not next to the store: a store whose disk is
// full keeps finished results in memory until it can take them (docs/server.md, Storage faults), which
// only works if the workers could still write them. One directory per store, so that a restart finds
// (and removes) what a killed daemon left.
std::filesystem::path default_work_dir(const std::string& db) {
  std::error_code ec;
  const auto abs = std::filesystem::weakly_canonical(db, ec);
  return std::filesystem::temp_directory_path() / ("wetgran-work-" + support::fnv1a_hex(ec ? db : abs.string()));
}

// The final checkpoints of done runs, which the runs that extend them continue from, are kept beside the store
// (docs/server.md, Extending runs): they belong to the store's runs as long as those are kept.
std::filesystem::path final_checkpoint_dir(const std::string& db) { return db + ".checkpoints"; }

}  // namespace

namespace net = boost::asio;

namespace {

bool write_port_file(const std::filesystem::path& path, unsigned short port) {
  try {
    support::write_atomically(path, std::to_string(port) + "\n");
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Polls until every session closed (or the grace period ended), then stops the io_context.
void drain(net::io_context& ioc, std::shared_ptr<net::steady_timer> timer, SessionRegistry& registry,
           std::chrono::steady_clock::time_point deadline) {
  timer->expires_after(std::chrono::milliseconds(50));
  timer->async_wait([&ioc, timer, &registry, deadline](const boost::system::error_code&) {
    if (registry.size() == 0 || std::chrono::steady_clock::now() >= deadline) {
      if (registry.size() != 0) Log::warn("shutdown: closing " + std::to_string(registry.size()) + " connections");
      ioc.stop();
      return;
    }
    drain(ioc, timer, registry, deadline);
  });
}

// A reason the daemon cannot start: the exit code (docs/exit-codes.md) and the message logged.
struct Refusal {
  int exit_code;
  std::string message;
};

// The address to listen on, refused without a token unless it is a loopback one or open writes are allowed.
net::ip::tcp::endpoint checked_endpoint(const DaemonConfig& config) {
  net::ip::tcp::endpoint endpoint;
  try {
    endpoint = parse_listen_address(config.listen);
  } catch (const std::exception& e) {
    throw Refusal{kExitUsage, e.what()};
  }
  if (!config.token) {
    if (!endpoint.address().is_loopback() && !config.allow_open_writes)
      throw Refusal{kExitUsage,
                    "refusing to listen on " + config.listen +
                        " without --token-file: anyone who can reach it could submit and cancel runs. Give --token-file "
                        "FILE (then POST and DELETE need the bearer token), listen on a loopback address such as "
                        "127.0.0.1, or pass --allow-open-writes to serve open writes anyway"};
    Log::warn("writes are open: no --token-file, so anyone who can connect to " + config.listen +
              " may submit and cancel runs");
  }
  return endpoint;
}

// The store, opened, with the runs a stopped daemon left running queued again (or failed).
std::unique_ptr<Store> open_store(const DaemonConfig& config) {
  std::unique_ptr<Store> store;
  try {
    StoreOptions so;
    so.max_attempts = config.max_attempts;
    so.readers = static_cast<int>(std::max(2u, config.http_threads + config.analysis_threads));
    store = std::make_unique<Store>(config.db, so);
  } catch (const StoreError& e) {
    throw Refusal{kExitStore, e.what()};
  } catch (const std::exception& e) {
    throw Refusal{kExitStore, std::string("cannot open store ") + config.db + ": " + e.what()};
  }
  Log::info("store " + config.db + " (schema version " + std::to_string(store->schema_version()) + ")");
  std::pair<int, int> recovered;
  try {
    recovered = store->runs().recover_interrupted();
  } catch (const StoreError& e) {
    throw Refusal{kExitStore, std::string("cannot recover interrupted runs: the store cannot be written (") +
                                  store_fault_reason(e.kind()) + "): " + e.what()};
  }
  const auto [requeued, failed] = recovered;
  if (requeued > 0) Log::info("recovered " + std::to_string(requeued) + " interrupted runs: running -> queued");
  if (failed > 0) Log::warn(std::to_string(failed) + " runs interrupted too often: running -> failed");
  return store;
}

// The executor the configuration names, with its folders beside the store unless given.
std::unique_ptr<Executor> daemon_executor(const DaemonConfig& config, Store& store, RunQueue& queue) {
  try {
    LocalOptions local = config.local;
    if (local.work_dir.empty()) local.work_dir = default_work_dir(config.db);
    if (local.final_checkpoints.empty()) local.final_checkpoints = final_checkpoint_dir(config.db);
    SlurmOptions slurm = config.slurm;
    if (slurm.final_checkpoints.empty()) slurm.final_checkpoints = local.final_checkpoints;  // one folder for both
    ExecutorConfig ec{config.executor, config.workers, local, slurm, {}};
    ec.still_wanted = [st = &store](const std::string& id) {
      auto run = st->runs().get_run(id);
      return run && !has_ended(run->state);
    };
    return make_executor(ec, queue);
  } catch (const std::exception& e) {
    throw Refusal{kExitUsage, e.what()};
  }
}

ApiOptions api_options(const DaemonConfig& config, const AdmissionLimits& admission) {
  ApiOptions ao;
  ao.admission = admission;
  ao.token = config.token;
  ao.web_root = config.web_root;
  ao.max_body_bytes = config.max_body_bytes;
  ao.max_large_responses = config.max_large_responses;
  return ao;
}

// Serves the API on `endpoint` until SIGINT or SIGTERM, then stops the listener, the sessions (within the
// grace period), the analysis pool, the studies and the queue, in that order.
int serve(const DaemonConfig& config, const net::ip::tcp::endpoint& endpoint, Store& store, RunQueue& queue,
          const AdmissionLimits& admission) {
  AnalysisPool analysis(config.analysis_threads, config.analysis_queue);
  Api api(store, queue, api_options(config, admission), &analysis);
  if (api.options().web_root.empty() || !std::filesystem::is_directory(api.options().web_root))
    Log::warn("no web page: web root '" + config.web_root.string() + "' is not a directory");
  else
    Log::info("web page from " + config.web_root.string());

  HttpOptions ho;
  ho.timeout = config.timeout;
  ho.max_body_bytes = config.max_body_bytes;

  const unsigned threads = std::max(1u, config.http_threads);
  net::io_context ioc(static_cast<int>(threads));
  // Installed before the port file announces the daemon, so that a SIGTERM right after it is a shutdown.
  net::signal_set signals(ioc, SIGINT, SIGTERM);
  SessionRegistry registry;
  auto listener = std::make_shared<HttpListener>(ioc, api, ho, registry);
  if (auto ec = listener->listen(endpoint)) {
    Log::error("cannot listen on " + config.listen + ": " + ec.message());
    queue.shutdown();
    return kExitListen;
  }
  const std::string where = endpoint.address().to_string() + ":" + std::to_string(listener->port());
  if (config.port_file && !write_port_file(*config.port_file, listener->port())) {
    Log::error("cannot write port file " + config.port_file->string());
    queue.shutdown();
    return kExitFailed;
  }

  queue.start();
  StudyManager studies(store, queue, admission);
  studies.start();
  listener->run();
  Log::info("wgserverd listening on http://" + where + " (" + std::to_string(config.workers) + " " +
            queue.executor_name() + " worker slots, " + std::to_string(analysis.threads()) + " analysis threads" +
            (config.token ? ", bearer token required for changes" : "") + ")");

  auto timer = std::make_shared<net::steady_timer>(ioc);
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    Log::info(std::string("received ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + ": shutting down");
    listener->stop();
    queue.begin_shutdown();  // no new runs start; running ones stop and are queued again
    registry.stop_all();
    drain(ioc, timer, registry, std::chrono::steady_clock::now() + config.shutdown_grace);
  });

  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back([&ioc] { ioc.run(); });
  ioc.run();
  for (auto& t : pool) t.join();
  // The fits still computing finish (their connections are closed); the waiting ones are dropped.
  analysis.shutdown();
  studies.stop();  // no new batches while the running runs stop

  Log::info("HTTP stopped; stopping " + std::to_string(queue.running()) + " running runs (they stay queued)");
  queue.shutdown();
  Log::info("shutdown complete");
  return kExitOk;
}

}  // namespace

int run_daemon(const DaemonConfig& config) {
  Log::set_level(config.log_level);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    const auto endpoint = checked_endpoint(config);
    auto store = open_store(config);
    RunQueue queue(*store);
    auto executor = daemon_executor(config, *store, queue);
    queue.attach(*executor);
    AdmissionLimits admission = config.admission;
    if (auto t = executor->max_threads()) admission.max_run_threads = *t;
    return serve(config, endpoint, *store, queue, admission);
  } catch (const Refusal& r) {
    Log::error(r.message);
    return r.exit_code;
  }
}

}  // namespace wetgran::server
