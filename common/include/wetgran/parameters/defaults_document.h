// The parameter tables and the protocol presets as one JSON document: GET /v1/defaults (what the results
// page reads for its defaults and ranges) and `wgsim parameters --json`.
#pragma once

#include <nlohmann/json.hpp>

namespace wetgran {

// {engine_version, run_parameters: [Parameter::describe()...], analysis_options: [...], presets:
// [describe_presets()...]}
nlohmann::json defaults_document();

}  // namespace wetgran
