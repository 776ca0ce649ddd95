// wgclient bands --eps --L: shear-band probabilities per phi and shear rate (GET /v1/shear-bands).
#include <memory>

#include <algorithm>

#include "analysis_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "bands_report.h"
#include "commands.h"
#include "exit_codes.h"
#include "run_counts.h"

namespace wgclient {
namespace {

int run_bands(Context& ctx, const AnalysisOptions& o) {
  const std::string format = output_format(ctx, o);
  const nlohmann::json doc = ctx.api.get("/v1/shear-bands", analysis_query(o));
  if (format == "json")
    ctx.print_json(doc);
  else if (format == "csv")
    write_bands_csv(ctx.out, doc);
  else
    print_bands_table(ctx.out, doc);
  if (doc.contains("error") && doc["error"].is_string()) {
    ctx.err << "wgclient: the daemon could not compute the shear-band probability: " << doc["error"].get<std::string>()
            << "\n";
    return kExitFailed;
  }
  if (!bands_points(doc).empty()) return kExitOk;
  // Nothing to show: say why, from what the daemon holds at this eps and L (every phi).
  const auto counts = count_runs(ctx.api, o.eps, o.L, std::nullopt);
  ctx.err << "wgclient: no shear-band probability: " << explain_empty(counts, o.eps, o.L, o.phi, analysis_values(o)["window"].get<bool>()) << "\n";
  return kExitEmpty;
}

}  // namespace

Command add_bands(CLI::App& app) {
  auto o = std::make_shared<AnalysisOptions>();
  CLI::App* cmd = app.add_subcommand("bands", "Shear-band probability per phi (and per shear rate)");
  std::vector<std::string> fit_only = wetgran::analysis_option_names();  // bootstrap, skip_sparse
  std::erase_if(fit_only, [](const std::string& n) {
    const auto filter = wetgran::filter_option_names();
    return std::find(filter.begin(), filter.end(), n) != filter.end();
  });
  add_analysis_options(*cmd, *o, false, fit_only);
  return {cmd, [o](Context& ctx) { return run_bands(ctx, *o); }};
}

}  // namespace wgclient
