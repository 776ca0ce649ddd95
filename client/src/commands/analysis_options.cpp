#include "analysis_options.h"

#include "errors.h"

namespace wgclient {

void add_analysis_options(CLI::App& cmd, AnalysisOptions& o, bool phi_required) {
  auto* phi = cmd.add_option("--phi", o.phi, phi_required ? "packing fraction" : "packing fraction (default: every phi)");
  if (phi_required) phi->required();
  cmd.add_option("--eps", o.eps, "capillary energy")->required();
  cmd.add_option("--L", o.L, "box side")->required();
  cmd.add_option("--filter", o.filter, "uniform-shear filter: local (the paper's literal reading) or amplitude; default: the daemon's")
      ->check(CLI::IsMember({"local", "amplitude"}));
  cmd.add_flag("--window", o.window, "filter and average the window-averaged stress and v_y");
  cmd.add_option("--threshold", o.threshold, "filter threshold (default 0.3; others are recomputed, slower)");
  cmd.add_option("--format", o.format, "table (default), json or csv")->check(CLI::IsMember({"table", "json", "csv"}));
}

Query analysis_query(const AnalysisOptions& o) {
  Query q;
  q.add_if("phi", o.phi).add("eps", o.eps).add("L", o.L).add_if("filter", o.filter);
  if (o.window) q.add("window", "true");
  q.add_if("threshold", o.threshold);
  return q;
}

std::string output_format(const Context& ctx, const AnalysisOptions& o) {
  if (ctx.options.json && o.format && *o.format != "json")
    throw UsageError("--json and --format " + *o.format + " contradict each other");
  return o.format.value_or(ctx.options.json ? "json" : "table");
}

}  // namespace wgclient
