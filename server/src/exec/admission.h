// Admission control: what this daemon agrees to compute, judged from the cost model (wetgran/run/run_cost.h)
// before anything is stored. A refused run or sweep is a 422 problem+json that names the field to change
// and gives the estimate next to the limit and the option that sets it.
#pragma once

#include <cstdint>
#include <vector>

#include "wetgran/run/run_spec.h"

namespace wetgran::server {

// Defaults a 2-core machine can serve (docs/server.md, "Admission control").
struct AdmissionLimits {
  double max_run_cpu_seconds = 86400;             // --max-run-cpu: one CPU-day per run
  std::uint64_t max_run_memory_bytes = 4ull << 30;  // --max-run-memory (estimated; workers' address space: --worker-memory)
  // --max-result-size: the result's JSON text (snapshots and frame); the daemon's memory while it ingests a
  // result is a multiple of it (docs/server.md, "Memory").
  std::uint64_t max_result_bytes = 32ull << 20;
  std::size_t max_sweep_runs = 5000;              // --max-sweep-runs
  double max_sweep_cpu_seconds = 14 * 86400.0;    // --max-sweep-cpu: a week of both cores
  // The most threads a run may have: the executor's (Executor::max_threads; local: --workers, as a run takes
  // one worker slot per thread); 0: no limit beyond the parameter's range.
  int max_run_threads = 0;
};

// Throws ApiError 422 when the run's threads, estimated CPU time, memory or result size exceed the limits.
void admit_run(const RunSpec& spec, const AdmissionLimits& limits);
// Throws ApiError 422 naming `snapshots` (or `frame` when the frame alone is over) when the run's estimated
// result is larger than limits.max_result_bytes. Part of admit_run.
void admit_result_size(const RunSpec& spec, const AdmissionLimits& limits);
// Throws ApiError 422 when a sweep of this many runs exceeds the limit (checked before a grid is expanded).
void admit_sweep_size(double runs, const AdmissionLimits& limits);
// The grid size, each run as admit_run, then the estimated CPU time of the whole sweep.
void admit_sweep(const std::vector<RunSpec>& specs, const AdmissionLimits& limits);

}  // namespace wetgran::server
