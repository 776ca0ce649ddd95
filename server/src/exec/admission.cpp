#include "exec/admission.h"

#include <cstdio>
#include <string>

#include "http/problem.h"
#include "wetgran/run/run_cost.h"

namespace wetgran::server {
namespace {

std::string g3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string mib(double bytes) { return g3(bytes / (1 << 20)) + " MiB"; }

}  // namespace

void admit_run(const RunSpec& spec, const AdmissionLimits& limits) {
  if (limits.max_run_threads > 0 && spec.threads > limits.max_run_threads) {
    const std::string allowed = "[1, " + std::to_string(limits.max_run_threads) + "]";
    throw unprocessable("threads: value " + std::to_string(spec.threads) + " is out of range (allowed: " + allowed +
                            "): this daemon has " + std::to_string(limits.max_run_threads) +
                            " worker slots (--workers) and a run takes one per thread, so it could never start",
                        "threads", allowed);
  }
  const RunCost c = estimate_cost(spec);
  const std::string what = " (" + g3(c.disks) + " disks x " + g3(c.steps) + " steps)";
  // The run length: the strain of a shear run, the time of a cosine or stress run (the same RunSpec field).
  const bool timed = timed_protocol(spec.protocol);
  if (c.cpu_seconds > limits.max_run_cpu_seconds)
    throw unprocessable("the run is estimated to need " + g3(c.cpu_seconds) + " CPU-seconds" + what +
                            ", more than this daemon's limit of " + g3(limits.max_run_cpu_seconds) +
                            " s (--max-run-cpu); " +
                            (timed ? "shorten the time or use a smaller box"
                                   : "shorten the strain, raise the shear rate or use a smaller box"),
                        run_length_name(spec.protocol),
                        "runs estimated at most " + g3(limits.max_run_cpu_seconds) + " CPU-seconds");
  if (c.memory_bytes > static_cast<double>(limits.max_run_memory_bytes))
    throw unprocessable("the run is estimated to need " + mib(c.memory_bytes) + " of memory" + what +
                            ", more than this daemon's limit of " +
                            mib(static_cast<double>(limits.max_run_memory_bytes)) +
                            " (--max-run-memory); use a smaller box or fewer snapshots",
                        spec.snapshots > 1000 ? "snapshots" : "L",
                        "runs estimated at most " + mib(static_cast<double>(limits.max_run_memory_bytes)));
  admit_result_size(spec, limits);
}

void admit_result_size(const RunSpec& spec, const AdmissionLimits& limits) {
  const RunCost c = estimate_cost(spec);
  const double limit = static_cast<double>(limits.max_result_bytes);
  if (c.result_bytes <= limit) return;
  const std::string estimate = "the run's result is estimated at " + mib(c.result_bytes) + " (" +
                               std::to_string(spec.snapshots) + " snapshots" +
                               (spec.frame ? ", a frame of " + g3(c.disks) + " disks: " + mib(c.frame_bytes) : "") +
                               "), more than this daemon's limit of " + mib(limit) + " (--max-result-size); ";
  const std::string allowed = "runs whose result is estimated at most " + mib(limit);
  if (c.frame_bytes > limit)  // fewer snapshots cannot help
    throw unprocessable(estimate + "set frame=false or use a smaller box", "frame", allowed);
  throw unprocessable(estimate + "take fewer snapshots" + (spec.profiles ? ", set profiles=false" : std::string()) +
                          (spec.frame ? " or set frame=false" : std::string()),
                      "snapshots", allowed);
}

void admit_sweep_size(double runs, const AdmissionLimits& limits) {
  if (runs > static_cast<double>(limits.max_sweep_runs))
    throw unprocessable("the grid has " + std::to_string(static_cast<long long>(runs)) +
                            " runs, more than this daemon's limit of " + std::to_string(limits.max_sweep_runs) +
                            " (--max-sweep-runs)",
                        "seeds", "at most " + std::to_string(limits.max_sweep_runs) + " runs per sweep");
}

void admit_sweep(const std::vector<RunSpec>& specs, const AdmissionLimits& limits) {
  admit_sweep_size(static_cast<double>(specs.size()), limits);
  double total = 0;
  for (const auto& s : specs) {
    admit_run(s, limits);
    total += estimate_cost(s).cpu_seconds;
  }
  if (total > limits.max_sweep_cpu_seconds)
    throw unprocessable("the sweep is estimated to need " + g3(total) +
                            " CPU-seconds in all, more than this daemon's limit of " +
                            g3(limits.max_sweep_cpu_seconds) + " s (--max-sweep-cpu); split it",
                        "seeds", "sweeps estimated at most " + g3(limits.max_sweep_cpu_seconds) + " CPU-seconds");
}

}  // namespace wetgran::server
