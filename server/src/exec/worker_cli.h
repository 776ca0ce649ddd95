// Command-line options of wgserverd's workers and admission control, kept next to their structs so that
// main.cpp only adds them.
#pragma once

#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "exec/admission.h"
#include "exec/local_executor.h"

namespace wetgran::server {

// The default worker is the wgsim installed or built next to wgserverd (`exe` is wgserverd's own path).
inline std::filesystem::path default_wgsim(const std::filesystem::path& exe) {
  for (const auto& cand : {exe.parent_path() / "wgsim", exe.parent_path() / ".." / "common" / "wgsim"}) {
    std::error_code ec;
    if (!exe.empty() && std::filesystem::is_regular_file(cand, ec)) return std::filesystem::weakly_canonical(cand, ec);
  }
  return "wgsim";
}

// Workers run in directories of their own, so a relative path with a directory part ("bin/wgsim") is made
// absolute against wgserverd's working directory; a bare name ("wgsim") stays a name for the PATH search.
inline std::string worker_program_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || !p.has_parent_path()) return path;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(p, ec);
  return ec ? path : abs.lexically_normal().string();
}

inline void add_worker_options(CLI::App& app, LocalOptions& o, AdmissionLimits& a, const std::filesystem::path& exe) {
  o.wgsim = default_wgsim(exe);
  auto* w = app.add_option_group("Workers", "each run is computed by a child process, wgsim --job");
  w->add_option("--wgsim", o.wgsim,
                "worker program (with --executor slurm: as seen from the compute nodes); a relative path with a "
                "directory is taken from wgserverd's working directory, a bare name from PATH")
      ->capture_default_str()
      ->transform([](std::string path) { return worker_program_path(path); });
  w->add_option("--work-dir", o.work_dir,
                "local workers' directory (default: wetgran-work-<hash of the store path> in the temporary directory)");
  w->add_option("--worker-cpu-factor", o.cpu_factor,
                "a local worker is stopped after max(--worker-cpu-min, this x the run's estimated CPU time)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  w->add_option_function<double>(
       "--worker-memory", [&o](double mib) { o.memory_bytes = static_cast<std::uint64_t>(mib) << 20; },
       "MiB: address-space limit of each local worker (default 8192; 0: none)")
      ->check(CLI::Range(0.0, 1e7));
  w->add_option("--checkpoint-every", o.checkpoint_every_seconds,
                "CPU seconds of a run between its checkpoints, from which it continues after a crash (0: none)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  w->add_option("--worker-cpu-min", o.cpu_min_seconds, "seconds: the smallest CPU-time limit of a local worker")
      ->check(CLI::Range(1.0, 1e9))
      ->capture_default_str();
  auto* g = app.add_option_group("Admission", "what the daemon accepts, judged from the cost model");
  g->add_option("--max-run-cpu", a.max_run_cpu_seconds, "seconds: refuse runs estimated to need more CPU time")
      ->check(CLI::Range(1.0, 1e12))
      ->capture_default_str();
  g->add_option_function<double>(
       "--max-run-memory",
       [&a](double mib) { a.max_run_memory_bytes = static_cast<std::uint64_t>(mib) << 20; },
       "MiB: refuse runs estimated to need more memory (default 4096)")
      ->check(CLI::Range(64.0, 1e7));
  g->add_option_function<double>(
       "--max-result-size",
       [&a](double mib) { a.max_result_bytes = static_cast<std::uint64_t>(mib * (1 << 20)); },
       "MiB: refuse runs whose result (JSON, frame included) is estimated to be larger (default 32)")
      ->check(CLI::Range(0.01, 1e6));
  g->add_option("--max-sweep-runs", a.max_sweep_runs, "refuse sweeps with more runs")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}))
      ->capture_default_str();
  g->add_option("--max-sweep-cpu", a.max_sweep_cpu_seconds, "seconds: refuse sweeps estimated to need more CPU time")
      ->check(CLI::Range(1.0, 1e15))
      ->capture_default_str();
}

}  // namespace wetgran::server
