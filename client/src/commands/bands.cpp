// wgclient bands --eps --L: shear-band probabilities per phi and shear rate (GET /v1/shear-bands).
#include <memory>
#include <stdexcept>

#include <algorithm>

#include "analysis_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "bands_report.h"
#include "commands.h"
#include "exit_codes.h"
#include "run_counts.h"
#include "wetgran/analysis/answers.h"
#include "wetgran/run/run_spec.h"

namespace wgclient {
namespace {

int run_bands(Context& ctx, const AnalysisOptions& o) {
  const std::string format = output_format(ctx, o);
  const nlohmann::json doc = ctx.api.get("/v1/shear-bands", analysis_query(o));
  wetgran::analysis::ShearBandsAnswer bands;
  try {
    bands = wetgran::analysis::shear_bands_answer_from_json(doc);
  } catch (const wetgran::ValidationError& e) {
    throw std::runtime_error(std::string("the daemon's answer to GET /v1/shear-bands is not a shear-band document: ") +
                             e.what());
  }
  if (format == "json")
    ctx.print_json(doc);
  else if (format == "csv")
    write_bands_csv(ctx.out, bands);
  else
    print_bands_table(ctx.out, bands);
  if (bands.error) {
    ctx.err << "wgclient: the daemon could not compute the shear-band probability: " << *bands.error << "\n";
    return kExitFailed;
  }
  if (!bands.points().empty()) return kExitOk;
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
    const auto bands = wetgran::band_option_names();
    return std::find(bands.begin(), bands.end(), n) != bands.end();
  });
  add_analysis_options(*cmd, *o, false, fit_only);
  return {cmd, [o](Context& ctx) { return run_bands(ctx, *o); }};
}

}  // namespace wgclient
