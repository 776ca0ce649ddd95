#include "analysis_options.h"

#include <algorithm>

#include "errors.h"
#include "wetgran/parameters/analysis_options.h"

namespace wgclient {

void add_analysis_options(CLI::App& cmd, AnalysisOptions& o, bool phi_required, std::vector<std::string> skip) {
  auto* phi = cmd.add_option("--phi", o.phi, phi_required ? "packing fraction" : "packing fraction (default: every phi)");
  if (phi_required) phi->required();
  cmd.add_option("--eps", o.eps, "capillary energy")->required();
  cmd.add_option("--L", o.L, "box side")->required();
  o.analysis = std::make_unique<wetgran::cli::ParameterOptions>(cmd, wetgran::analysis_options(), "Analysis options", skip);
  o.skipped = std::move(skip);
  add_run_selection_options(cmd, o.selection);
  cmd.add_option("--format", o.format, "table (default), json or csv")->check(CLI::IsMember({"table", "json", "csv"}));
}

nlohmann::json analysis_values(const wetgran::cli::ParameterOptions& options, const std::vector<std::string>& skipped) {
  nlohmann::json given;
  try {
    given = options.given();
  } catch (const wetgran::ValidationError& e) {
    throw UsageError(wetgran::cli::option_for_field(wetgran::analysis_options(), e.field()) + ": " + e.detail() +
                     " (allowed: " + e.allowed() + ")");
  }
  nlohmann::json values = nlohmann::json::object();
  for (const auto& p : wetgran::analysis_options())
    if (std::find(skipped.begin(), skipped.end(), p.name) == skipped.end())
      values[p.name] = given.contains(p.name) ? given[p.name] : p.default_value;
  return values;
}

void add_analysis_query(Query& q, const nlohmann::json& values) {
  for (const auto& [name, v] : values.items()) q.add(name, v.is_string() ? v.get<std::string>() : v.dump());
}

nlohmann::json analysis_values(const AnalysisOptions& o) { return analysis_values(*o.analysis, o.skipped); }

Query analysis_query(const AnalysisOptions& o) {
  Query q;
  q.add_if("phi", o.phi).add("eps", o.eps).add("L", o.L);
  add_analysis_query(q, analysis_values(o));
  add_run_selection_query(q, o.selection);
  return q;
}

std::string output_format(const Context& ctx, const AnalysisOptions& o) {
  if (ctx.options.json && o.format && *o.format != "json")
    throw UsageError("--json and --format " + *o.format + " contradict each other");
  return o.format.value_or(ctx.options.json ? "json" : "table");
}

}  // namespace wgclient
