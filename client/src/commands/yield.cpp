// wgclient yield --phi --eps --L: the stress protocol's thresholds at one point (GET /v1/stress-flow): the
// static yield stress sigma_y and the arrest stress under stress control sigma_a_stress, each with its
// bracket of held stresses, their ratio, and the rate-controlled sigma_a of the shear runs beside them.
// Document: docs/analysis.md, Stress runs.
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "errors.h"
#include "exit_codes.h"
#include "format.h"
#include "point_options.h"
#include "run_filter.h"
#include "wetgran/analysis/stress_flow_curve.h"
#include "wetgran/units.h"

namespace wgclient {
namespace {

namespace wa = wetgran::analysis;

struct YieldOptions {
  std::optional<double> phi, eps, L;
  RunSelection selection;
  bool json = false;
};

// "(below, above]" of a bracket, "?" for a side no level gives.
std::string bracket_text(const wa::StressBracket& b) {
  return "(" + (b.below ? sig(*b.below) : std::string("?")) + ", " + (b.above ? sig(*b.above) : std::string("?")) + "]";
}

// The bracket's value ± its error (held_bracket.h's), "-" unless it is closed.
std::string midpoint_text(const wa::StressBracket& b) {
  if (!b.closed() || !b.value || !b.err) return "-";
  return value_err(*b.value, *b.err);
}

// The hold the bracket is read at and whether doubling it changed a verdict at the ends.
std::string hold_text(const wa::StressBracket& b) {
  if (!b.hold) return "-";
  return sig(*b.hold) + (b.converged ? ", converged" : b.closed() ? ", not converged" : "");
}

std::string count_levels(const std::vector<wa::StressLevel>& levels) {
  int runs = 0;
  for (const auto& l : levels) runs += l.flowing + static_cast<int>(l.arrested.size());
  return std::to_string(levels.size()) + " stresses, " + std::to_string(runs) + " runs";
}

// One row per threshold (value = the bracket's midpoint ± its half-width), the ratio and the shear fit's
// sigma_a; then the document's warnings.
void print_yield(std::ostream& out, const wa::StressFlowCurve& c) {
  const std::string unit = wetgran::units::kStressUnit;
  out << "phi " << sig(c.key.phi) << ", eps " << sig(c.key.eps) << ", L " << sig(c.key.L) << "\n";
  Table t({{"quantity"},
           {with_unit("value", unit), Table::Align::Right},
           {with_unit("bracket", unit)},
           {with_unit("hold", wetgran::units::kTimeUnit)},
           {"from"}});
  t.add_row({"sigma_y (held from rest)", midpoint_text(c.yield), bracket_text(c.yield), hold_text(c.yield),
             count_levels(c.from_rest)});
  t.add_row({"sigma_a_stress (held after flow)", midpoint_text(c.arrest), bracket_text(c.arrest), hold_text(c.arrest),
             count_levels(c.after_flow)});
  t.add_row({"sigma_y / sigma_a_stress", c.ratio ? sig(*c.ratio) : "-", "", "", "bracket midpoints"});
  const nlohmann::json fit = c.shear_fit.value_or(nlohmann::json());
  const auto runs = fit.is_object() && fit.contains("runs") ? fit["runs"].value("used", 0) : 0;
  t.add_row({"sigma_a (rate-controlled fit)",
             fit.is_object() ? value_err(fit.value("sigma_a", nlohmann::json()), fit.value("sigma_a_err", nlohmann::json()))
                             : "-",
             "", "", fit.is_object() ? "a of a + b shear_rate^2, " + std::to_string(runs) + " shear runs" : "no shear runs"});
  t.print(out);
  for (const auto& w : c.warnings) out << "warning: " << w << "\n";
}

int run_yield(Context& ctx, const YieldOptions& o) {
  Query q;
  q.add_if("phi", o.phi);
  q.add_if("eps", o.eps);
  q.add_if("L", o.L);
  add_run_selection_query(q, o.selection);
  nlohmann::json doc;
  try {
    doc = ctx.api.get("/v1/stress-flow", q);
  } catch (const ServerError& e) {
    if (e.status() != 404) throw;
    ctx.err << "wgclient: " << e.what() << " (submit stress runs: wgclient sweep --protocol stress ...)\n";
    return kExitEmpty;
  }
  const wa::StressFlowCurve c = read_document<wa::StressFlowCurve>(
      doc, "/v1/stress-flow", "a stress flow-curve document",
      [](const nlohmann::json& j) { return wa::stress_flow_curve_from_json(j); });
  if (o.json || ctx.options.json)
    ctx.print_json(doc);
  else
    print_yield(ctx.out, c);
  if (c.from_rest.empty() && c.after_flow.empty()) {
    ctx.err << "wgclient: no done stress runs at this point yet\n";
    return kExitEmpty;
  }
  return c.yield.closed() || c.arrest.closed() ? kExitOk : kExitFailed;
}

}  // namespace

Command add_yield(CLI::App& app) {
  auto o = std::make_shared<YieldOptions>();
  CLI::App* cmd = app.add_subcommand(
      "yield", "sigma_y and sigma_a_stress with their brackets, their ratio and the rate-controlled sigma_a (stress protocol)");
  add_point_option(*cmd, "phi", o->phi, true);
  add_point_option(*cmd, "eps", o->eps, true);
  add_point_option(*cmd, "L", o->L, true);
  add_run_selection_options(*cmd, o->selection);
  cmd->add_flag("--json", o->json, "print the daemon's JSON document");
  return {cmd, [o](Context& ctx) { return run_yield(ctx, *o); }};
}

}  // namespace wgclient
