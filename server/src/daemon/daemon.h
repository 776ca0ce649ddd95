// The composition root of wgserverd: store + run queue + executor + API + analysis pool + HTTP listener,
// signal handling and graceful shutdown. Exit codes (wetgran/exit_codes.h): 0 clean shutdown, 1 unexpected
// error, 2 bad usage, 6 store cannot be used (cannot open, not SQLite, not a wetgran store, newer schema, in
// use), 7 cannot listen.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "exec/admission.h"
#include "api/large_responses.h"
#include "exec/local_executor.h"
#include "daemon/log.h"
#include "exec/slurm_executor.h"
#include "wetgran/exit_codes.h"

namespace wetgran::server {

struct DaemonConfig {
  std::string db = "wetgran.db";
  std::string listen = "127.0.0.1:8080";
  unsigned workers = 1;
  std::string executor = "local";  // or "slurm"
  LocalOptions local;               // local worker processes (work_dir empty: default_work_dir in daemon.cpp)
  AdmissionLimits admission;
  SlurmOptions slurm;               // with executor "slurm" (docs/slurm.md)
  std::optional<std::string> token;  // contents of --token-file
  bool allow_open_writes = false;     // without a token, listen on a non-loopback address anyway
  std::filesystem::path web_root;
  LogLevel log_level = LogLevel::Info;
  std::size_t max_body_bytes = 1 << 20;
  std::chrono::milliseconds timeout{30000};
  unsigned http_threads = 2;
  unsigned analysis_threads = 2;     // threads computing /v1/fits and /v1/shear-bands (analysis_pool.h)
  std::size_t analysis_queue = 16;   // analysis requests waiting for such a thread; more are refused (503)
  std::size_t max_large_responses = kDefaultMaxLargeResponses;  // exports and acceptance documents in flight
  std::optional<std::filesystem::path> port_file;  // written with the bound port once listening
  int max_attempts = 5;
  std::chrono::milliseconds shutdown_grace{10000};
};

// Without a token anyone who can connect may submit and cancel runs ("open writes"): the daemon warns,
// and refuses (kExitUsage) a non-loopback listen address unless allow_open_writes is set.
// Runs until SIGTERM/SIGINT; returns the exit code.
int run_daemon(const DaemonConfig& config);

}  // namespace wetgran::server
