// The run parameters shared by `submit` and `sweep` beyond the grid: protocol, force law, numerics,
// priority, and --param KEY=VALUE for any other field of the run spec (docs/engine.md). Only options
// given are sent: the daemon fills in its defaults and is the one that validates ranges.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace wgclient {

struct EngineOptions {
  std::optional<double> strain, strain_skip, C, alpha, dt_factor;
  std::optional<int> snapshots, priority;
  std::optional<std::string> dt, integrator;
  std::vector<std::string> params;  // KEY=VALUE
};

void add_engine_options(CLI::App& cmd, EngineOptions& o);
// Writes the given options into a POST body. Throws UsageError on a malformed --dt or --param.
void apply_engine_options(const EngineOptions& o, nlohmann::json& body);

}  // namespace wgclient
