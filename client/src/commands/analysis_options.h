// Options shared by `fit` and `bands`: the uniform-shear filter (docs/analysis.md) and the output format.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "api.h"
#include "context.h"

namespace wgclient {

struct AnalysisOptions {
  std::optional<double> phi;
  double eps = 0, L = 0;
  std::optional<std::string> filter;  // local | amplitude
  bool window = false;
  std::optional<double> threshold;
  std::optional<std::string> format;  // table | json | csv
};

void add_analysis_options(CLI::App& cmd, AnalysisOptions& o, bool phi_required);
Query analysis_query(const AnalysisOptions& o);
// --format, or json under --json, else table. Throws UsageError when --json and --format disagree.
std::string output_format(const Context& ctx, const AnalysisOptions& o);

}  // namespace wgclient
