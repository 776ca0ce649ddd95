// Options shared by `fit` and `bands`: the point, the analysis options (the table in
// parameters/analysis_options.h; docs/analysis.md) and the output format.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

#include "wetgran/cli/parameter_options.h"

#include "api.h"
#include "context.h"
#include "run_filter.h"

namespace wgclient {

struct AnalysisOptions {
  std::optional<double> phi;
  double eps = 0, L = 0;
  std::unique_ptr<wetgran::cli::ParameterOptions> analysis;  // the analysis-option table's options
  std::vector<std::string> skipped;                          // table options this command does not take
  std::optional<std::string> format;                         // table | json | csv
  RunSelection selection;                                    // which runs of the point (run_filter.h)
};

// `skip`: analysis options the command does not take (bands: bootstrap, skip_sparse).
void add_analysis_options(CLI::App& cmd, AnalysisOptions& o, bool phi_required, std::vector<std::string> skip = {});
// Every analysis option of `options` but the `skipped` ones: given, or the table's default. Throws
// UsageError on a malformed value, naming the option.
nlohmann::json analysis_values(const wetgran::cli::ParameterOptions& options, const std::vector<std::string>& skipped);
// The same for the options of a command made by add_analysis_options.
nlohmann::json analysis_values(const AnalysisOptions& o);
// Adds every value of analysis_values to `q` (strings as they are, numbers and booleans as JSON).
void add_analysis_query(Query& q, const nlohmann::json& values);
// The query of the point, with every analysis option the command takes, given or the table's default: the
// daemon is told exactly what the user sees. Throws UsageError.
Query analysis_query(const AnalysisOptions& o);
// --format, or json under --json, else table. Throws UsageError when --json and --format disagree.
std::string output_format(const Context& ctx, const AnalysisOptions& o);

}  // namespace wgclient
