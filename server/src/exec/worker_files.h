// The files of one wgsim worker, in the run's own directory (local worker processes and Slurm tasks):
//   job.json       the run's parameters (RunSpec JSON), written by the daemon
//   parent.json    the parameters of the run it extends, if it extends one (worker_process.h, WorkerExtension)
//   progress.json  {"progress", "step", "steps", "wall_seconds"}, rewritten atomically by wgsim as it runs
//   result.json    the run result, written atomically by wgsim when the run ends (ok, failed or cancelled);
//                  before it, its stored form, which is what the daemon reads (wetgran/run/stored_result.h)
//   worker.log     wgsim's stderr (its error message, if any, is the last line)
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"

namespace wetgran::server {

std::optional<std::string> read_file(const std::filesystem::path& path);
// nullopt when missing or not valid JSON.
std::optional<nlohmann::json> read_json(const std::filesystem::path& path);
// The last non-empty line of a log (its error message), at most 300 characters.
std::string log_tail(const std::filesystem::path& path);
// A worker's progress file, nullopt when missing or unreadable.
std::optional<Progress> read_progress(const std::filesystem::path& path);

}  // namespace wetgran::server
