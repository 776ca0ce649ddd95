// The run filters of `list` and `export`: the options and the query of GET /v1/runs' filters
// (docs/api.md, GET /v1/runs), defined once.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "api.h"

namespace wgclient {

struct RunFilter {
  std::optional<std::string> state, protocol, sweep;
  std::optional<double> phi, eps, L, shear_rate;
};

// --state (described by `state_help`), --protocol, --phi, --eps, --L, --shear-rate, --sweep.
void add_run_filter_options(CLI::App& cmd, RunFilter& f, const std::string& state_help);
// Adds the given filters to `q`.
void add_run_filter_query(Query& q, const RunFilter& f);

}  // namespace wgclient
