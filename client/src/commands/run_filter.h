// The run filters of `list` and `export`: the options and the query of GET /v1/runs' filters
// (docs/api.md, GET /v1/runs), defined once.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "api.h"

namespace wgclient {

// The filters that choose among the runs of a point: --sweep, --study and one option per protocol option of
// the run-parameter table (wetgran/parameters/run_filters.h), each value passed as given.
struct RunSelection {
  std::vector<std::pair<std::string, std::optional<std::string>>> values;  // name, value when given
};

struct RunFilter {
  std::optional<std::string> state, protocol;
  std::optional<double> phi, eps, L, shear_rate;
  RunSelection selection;
};

// --state (described by `state_help`), --protocol, --phi, --eps, --L, --shear-rate and the run selection.
void add_run_filter_options(CLI::App& cmd, RunFilter& f, const std::string& state_help);
// Adds the given filters to `q`.
void add_run_filter_query(Query& q, const RunFilter& f);
// --sweep, --study and the protocol options' flags (--strain, --snapshots, --integrator, ...).
void add_run_selection_options(CLI::App& cmd, RunSelection& s);
void add_run_selection_query(Query& q, const RunSelection& s);

}  // namespace wgclient
