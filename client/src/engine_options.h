// The run parameters of `submit` and `sweep`: one option per parameter of the run-parameter table
// (parameters/run_parameters.h; `sweep` takes its grid fields as lists itself), --preset (a protocol preset,
// parameters/protocol_presets.h), the queue priority, and --param KEY=VALUE for a field by its JSON name.
// Only options given are sent; the daemon fills in the defaults and checks the ranges (the same table, so
// the help shows its defaults and ranges).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "wetgran/cli/parameter_options.h"

namespace wgclient {

struct EngineOptions {
  std::unique_ptr<wetgran::cli::ParameterOptions> run;
  std::optional<int> priority;
  std::string preset;
  CLI::Option* preset_option = nullptr;  // given: preset is the name
  std::vector<std::string> params;  // KEY=VALUE
};

// `skip`: run parameters the command takes in its own form (sweep's lists). With `required_options`, the
// state point's options are required.
void add_engine_options(CLI::App& cmd, EngineOptions& o, const std::vector<std::string>& skip, bool required_options);
// Writes the given options into a POST body. Throws UsageError on a malformed value or --param.
void apply_engine_options(const EngineOptions& o, nlohmann::json& body);

}  // namespace wgclient
