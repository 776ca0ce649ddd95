// Subprocess: runs a program (no shell) and collects its exit code, stdout and stderr. Used by the
// Slurm executor for sbatch, squeue, scontrol, sacct and scancel.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace wetgran::server {

struct CommandResult {
  int exit_code = -1;     // the program's exit status; 127 when it could not be started, 128+N on signal N
  std::string out, err;   // what it wrote (each capped at a few MB)
  bool timed_out = false;
  bool ok() const { return exit_code == 0 && !timed_out; }
  std::string summary() const;  // "exit 1: <first line of stderr>"
};

// argv[0] is looked up in PATH. Killed (SIGKILL) after `timeout`.
CommandResult run_command(const std::vector<std::string>& argv,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace wetgran::server
