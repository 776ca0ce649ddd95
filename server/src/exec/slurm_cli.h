// Command-line options of the Slurm executor (wgserverd --executor slurm ...), kept next to
// SlurmOptions so that main.cpp only adds them.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "exec/slurm_executor.h"

namespace wetgran::server {

// The worker program (--wgsim) is a general option of wgserverd (worker_cli.h), shared with local workers.
inline void add_slurm_options(CLI::App& app, SlurmOptions& o) {
  auto* g = app.add_option_group("Slurm executor", "with --executor slurm");
  g->add_option("--spool", o.spool, "spool directory shared with the compute nodes (same path there)")
      ->capture_default_str();
  g->add_option("--slurm-max-jobs", o.max_jobs, "runs handed to Slurm at once, whatever their threads")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  g->add_option("--slurm-partition", o.partition, "partition (default: the cluster's default)");
  g->add_option("--slurm-cpus", o.cpus_per_task, "--cpus-per-task of each run, at least (a run with more threads gets one CPU per thread)")->check(CLI::Range(1, 1024))
      ->capture_default_str();
  g->add_option_function<double>(
       "--slurm-time", [&o](double m) { o.time_limit_minutes = m; },
       "fixed time limit in minutes (default: estimated from the run's cost x margin + 2 min)")
      ->check(CLI::Range(1.0, 1e6));
  g->add_option("--slurm-time-margin", o.time_margin, "factor on the estimated cost for the time limit")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  g->add_option("--slurm-job-name", o.job_name, "Slurm job name of the arrays (squeue -n)")->capture_default_str();
  g->add_option("--sbatch-arg", o.sbatch_args, "extra sbatch option, repeatable (e.g. --sbatch-arg=--account=phys)")
      ->allow_extra_args(false);
  g->add_option_function<double>(
       "--slurm-poll", [&o](double s) { o.poll_interval = std::chrono::milliseconds(static_cast<long>(s * 1000)); },
       "seconds between squeue polls (default 1)")
      ->check(CLI::Range(0.05, 600.0));
  g->add_option("--slurm-max-resubmits", o.max_resubmits,
                "submissions of a run again, from its checkpoint, after Slurm ended it at its time limit, "
                "preempted it or lost its node")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  g->add_option("--slurm-array-max", o.max_array, "tasks per job array (the cluster's MaxArraySize - 1 at most)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
}

}  // namespace wetgran::server
