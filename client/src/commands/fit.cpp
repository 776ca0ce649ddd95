// wgclient fit --phi --eps --L: the arrest-stress fit (GET /v1/fits) with uncertainties, the theory,
// the ratios and the error-vs-CPU-time projection. Without --phi: one line per phi at (eps, L).
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "analysis_options.h"
#include "commands.h"
#include "errors.h"
#include "exit_codes.h"
#include "fit_csv.h"
#include "run_counts.h"
#include "wetgran/report/fit_report.h"
#include "wetgran/run/run_spec.h"

namespace wgclient {
namespace {

namespace report = wetgran::report;
namespace wa = wetgran::analysis;

// The analysis layer's message when a shear rate in the window has too few runs: --skip-sparse helps.
constexpr char kSparseRatesError[] = "too few runs:";

// Runs that ended failed or cancelled have no result, so the Fit document does not count them.
report::FitReportExtras extras_of(const StateCounts& c) {
  report::FitReportExtras e;
  e.failed = c.failed;
  e.cancelled = c.cancelled;
  return e;
}

int empty_answer(Context& ctx, const AnalysisOptions& o) {
  const auto counts = count_runs(ctx.api, o.eps, o.L, std::nullopt);
  ctx.err << "wgclient: no fit: " << explain_empty(counts, o.eps, o.L, o.phi, analysis_values(o)["window"].get<bool>())
          << "\n";
  return kExitEmpty;
}

int run_fit(Context& ctx, const AnalysisOptions& o) {
  const std::string format = output_format(ctx, o);
  const Query q = analysis_query(o);
  nlohmann::json doc;
  try {
    doc = ctx.api.get("/v1/fits", q);
  } catch (const ServerError& e) {
    if (e.status() == 404 && o.phi) return empty_answer(ctx, o);  // the point has no runs at all
    throw;
  }
  // One point's answer, or the list at (eps, L); a document that is not one of them is the daemon's fault.
  std::vector<wa::FitAnswer> fits;
  std::optional<wa::FitAnswers> list;
  try {
    if (o.phi)
      fits.push_back(wa::fit_answer_from_json(doc));
    else
      fits = (list = wa::fit_answers_from_json(doc))->fits;
  } catch (const wetgran::ValidationError& e) {
    throw std::runtime_error(std::string("the daemon's answer to GET /v1/fits is not a fit document: ") + e.what());
  }
  const std::string error = o.phi ? fits.front().error : "";
  const bool sparse = !analysis_values(o)["skip_sparse"].get<bool>() && error.rfind(kSparseRatesError, 0) == 0;
  const std::string hint = sparse ? "(--skip-sparse leaves such shear rates out of the fit)" : "";

  if (format == "json") {
    ctx.print_json(doc);
  } else if (format == "csv") {
    write_fit_csv(ctx.out, fits);
  } else if (o.phi) {
    const auto ended = count_runs(ctx.api, o.eps, o.L, o.phi, {wetgran::RunState::Failed, wetgran::RunState::Cancelled});
    report::FitReportExtras e = ended.count(*o.phi) ? extras_of(ended.at(*o.phi)) : report::FitReportExtras{};
    e.no_fit_hint = hint;
    report::print_fit_table(ctx.out, fits.front(), e);
  } else {
    std::map<double, report::FitReportExtras> by_phi;
    for (const auto& [phi, c] : count_runs(ctx.api, o.eps, o.L, std::nullopt, {wetgran::RunState::Failed, wetgran::RunState::Cancelled}))
      by_phi[phi] = extras_of(c);
    report::print_fit_summary(ctx.out, *list, by_phi);
  }

  if (!o.phi) return fits.empty() ? empty_answer(ctx, o) : kExitOk;
  if (fits.front().fit) return kExitOk;
  if (fits.front().runs_done.value_or(0) == 0) return empty_answer(ctx, o);  // runs there, none done
  // Runs there, but too few (or too few rates) to fit: the daemon says why, with status 200.
  ctx.err << "wgclient: no fit at phi = " << *o.phi
          << (format == "table" ? std::string(" (see above)") : ": " + error + (hint.empty() ? "" : " " + hint))
          << "\n";
  return kExitFailed;
}

}  // namespace

Command add_fit(CLI::App& app) {
  auto o = std::make_shared<AnalysisOptions>();
  CLI::App* cmd = app.add_subcommand("fit", "Arrest-stress fit sigma = a + b gd^2 with theory, ratios and cost");
  add_analysis_options(*cmd, *o, false);
  return {cmd, [o](Context& ctx) { return run_fit(ctx, *o); }};
}

}  // namespace wgclient
