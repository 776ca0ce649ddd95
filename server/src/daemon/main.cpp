// wgserverd: the wetgran daemon. See docs/server.md.
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "daemon/daemon.h"
#include "exec/slurm_cli.h"
#include "exec/worker_cli.h"
#include "http/static_files.h"

namespace {

using namespace wetgran::server;

// The options read into something else than DaemonConfig once parsed.
struct MainOptions {
  std::string token_file, web_root, log_level = "info", port_file;
  double timeout_s = 30;
};

// The daemon's own options (the worker and Slurm options are added by their parts).
void add_daemon_options(CLI::App& app, DaemonConfig& cfg, MainOptions& o) {
  app.add_option("--db", cfg.db, "SQLite store (created if missing)")->capture_default_str();
  app.add_option("--listen", cfg.listen, "address:port to listen on (port 0: any free port)")->capture_default_str();
  app.add_option("--workers", cfg.workers, "worker slots (cores): a run takes one per thread while it computes (0: queue only, compute nothing)")
      ->capture_default_str();
  app.add_option("--executor", cfg.executor, "where runs are computed")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  app.add_option("--token-file", o.token_file, "file holding the bearer token required on POST/DELETE requests")
      ->check(CLI::ExistingFile);
  app.add_flag("--allow-open-writes", cfg.allow_open_writes,
               "without --token-file, listen on a non-loopback address anyway (anyone reaching it may write)");
  app.add_option("--web-root", o.web_root, "directory of the web page (default: installed share dir or source web/)");
  app.add_option("--log-level", o.log_level, "debug, info, warn, error, off")
      ->check(CLI::IsMember({"debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--max-body", cfg.max_body_bytes, "request body limit in bytes")
      ->check(CLI::Range(1024ul, 1ul << 30))
      ->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "seconds allowed per request read/write and idle keep-alive")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--http-threads", cfg.http_threads, "threads serving HTTP")->check(CLI::Range(1u, 64u))->capture_default_str();
  app.add_option("--analysis-threads", cfg.analysis_threads, "threads computing fits and shear bands")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app.add_option("--analysis-queue", cfg.analysis_queue,
                 "fit and shear-band requests waiting for an analysis thread; more are answered 503")
      ->check(CLI::Range(std::size_t{0}, std::size_t{100000}))
      ->capture_default_str();
  app.add_option("--max-large-responses", cfg.max_large_responses,
                 "exports and acceptance documents being sent at once (each may hold a whole run's rows or "
                 "verdicts); more are answered 503")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000}))
      ->capture_default_str();
  app.add_option("--port-file", o.port_file, "write the bound port to this file once listening");
  app.add_option("--max-attempts", cfg.max_attempts, "a run interrupted this many times by daemon crashes is failed")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

// The one token of a --token-file, without surrounding white space; nullopt when the file cannot be read, is
// empty or holds more than one word.
std::optional<std::string> read_token_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string token = ss.str();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.front()))) token.erase(0, 1);
  if (!in || token.empty() || token.find_first_of(" \t\r\n") != std::string::npos) return std::nullopt;
  return token;
}

}  // namespace

int main(int argc, char** argv) {
  DaemonConfig cfg;
  cfg.workers = std::max(1u, std::thread::hardware_concurrency());
  CLI::App app{"wgserverd: the wetgran simulation service (HTTP API, persistent queue, worker pool)"};
  MainOptions o;
  add_daemon_options(app, cfg, o);
  {
    std::error_code ec;
    add_worker_options(app, cfg.local, cfg.admission, std::filesystem::read_symlink("/proc/self/exe", ec));
  }
  add_slurm_options(app, cfg.slurm);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? wetgran::kExitOk : wetgran::kExitUsage;
  }
  cfg.slurm.wgsim = cfg.local.wgsim;
  cfg.slurm.checkpoint_every_seconds = cfg.local.checkpoint_every_seconds;
  cfg.log_level = log_level_from_string(o.log_level);
  cfg.timeout = std::chrono::milliseconds(static_cast<long long>(o.timeout_s * 1000));
  if (!o.port_file.empty()) cfg.port_file = o.port_file;
  if (!o.token_file.empty()) {
    auto token = read_token_file(o.token_file);
    if (!token) {
      std::cerr << "wgserverd: --token-file " << o.token_file << " must hold one non-empty token\n";
      return wetgran::kExitUsage;
    }
    cfg.token = *token;
  }
  cfg.web_root = o.web_root.empty() ? default_web_root(argv[0]) : std::filesystem::path(o.web_root);
  if (o.web_root.empty()) {
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) cfg.web_root = default_web_root(exe);
  }
  try {
    return run_daemon(cfg);
  } catch (const std::exception& e) {
    std::cerr << "wgserverd: fatal: " << e.what() << "\n";
    return wetgran::kExitFailed;
  }
}
