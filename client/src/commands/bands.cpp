// wgclient bands --eps --L: shear-band probabilities per phi and shear rate (GET /v1/shear-bands).
#include <memory>

#include "analysis_options.h"
#include "bands_report.h"
#include "commands.h"
#include "exit_codes.h"

namespace wgclient {
namespace {

int run_bands(Context& ctx, const AnalysisOptions& o) {
  const std::string format = output_format(ctx, o);
  const nlohmann::json doc = ctx.api.get("/v1/shear-bands", analysis_query(o));
  if (format == "json") ctx.print_json(doc);
  else if (format == "csv") write_bands_csv(ctx.out, doc);
  else print_bands_table(ctx.out, doc);
  return kExitOk;
}

}  // namespace

Command add_bands(CLI::App& app) {
  auto o = std::make_shared<AnalysisOptions>();
  CLI::App* cmd = app.add_subcommand("bands", "Shear-band probability per phi (and per shear rate)");
  add_analysis_options(*cmd, *o, false);
  return {cmd, [o](Context& ctx) { return run_bands(ctx, *o); }};
}

}  // namespace wgclient
