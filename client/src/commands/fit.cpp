// wgclient fit --phi --eps --L: the arrest-stress fit (GET /v1/fits) with uncertainties, the theory,
// the ratios and the error-vs-CPU-time projection. Without --phi: one line per phi at (eps, L).
#include <memory>

#include "analysis_options.h"
#include "commands.h"
#include "exit_codes.h"
#include "fit_report.h"

namespace wgclient {
namespace {

struct FitExtras {
  std::optional<int> bootstrap;
  bool skip_sparse = false;
};

int run_fit(Context& ctx, const AnalysisOptions& o, const FitExtras& extras) {
  const std::string format = output_format(ctx, o);
  Query q = analysis_query(o);
  if (extras.bootstrap) q.add("bootstrap", std::to_string(*extras.bootstrap));
  if (extras.skip_sparse) q.add("skip_sparse", "true");
  const nlohmann::json doc = ctx.api.get("/v1/fits", q);
  if (format == "json") ctx.print_json(doc);
  else if (format == "csv") write_fit_csv(ctx.out, doc);
  else if (o.phi) print_fit_table(ctx.out, doc);
  else print_fit_summary(ctx.out, doc);
  // One point that could not be fitted (too few runs or rates): the daemon says why, with status 200.
  if (o.phi && doc.contains("error") && doc["error"].is_string()) {
    ctx.err << "wgclient: no fit at phi = " << *o.phi
            << (format == "table" ? std::string(" (see above)") : ": " + doc["error"].get<std::string>()) << "\n";
    return kExitServerError;
  }
  return kExitOk;
}

}  // namespace

Command add_fit(CLI::App& app) {
  auto o = std::make_shared<AnalysisOptions>();
  CLI::App* cmd = app.add_subcommand("fit", "Arrest-stress fit sigma = a + b gd^2 with theory, ratios and cost");
  add_analysis_options(*cmd, *o, false);
  auto fit = std::make_shared<FitExtras>();
  cmd->add_option("--bootstrap", fit->bootstrap, "bootstrap replicas over runs (default: the daemon's, 200)");
  cmd->add_flag("--skip-sparse", fit->skip_sparse, "leave out shear rates with fewer than 2 usable runs");
  return {cmd, [o, fit](Context& ctx) { return run_fit(ctx, *o, *fit); }};
}

}  // namespace wgclient
