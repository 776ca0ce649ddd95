// wgclient critical [--phi --eps --L]: the cosine protocol's critical force per point (GET
// /v1/critical-forces), and wgclient universality [--L]: every point with B fitted (GET /v1/universality).
// Documents: docs/analysis.md, Critical force and universality.
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "point_options.h"
#include "run_filter.h"
#include "errors.h"
#include "exit_codes.h"
#include "format.h"
#include "wetgran/analysis/critical_force.h"
#include "wetgran/analysis/universality.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/units.h"

namespace wgclient {
namespace {

namespace wa = wetgran::analysis;

struct CriticalOptions {
  std::optional<double> phi, eps, L;
  RunSelection selection;
  bool json = false;
};

Query point_query(const CriticalOptions& o) {
  Query q;
  q.add_if("phi", o.phi);
  q.add_if("eps", o.eps);
  q.add_if("L", o.L);
  add_run_selection_query(q, o.selection);
  return q;
}

// One row per point: phi, eps, L, F_c and its reading, the ramp's quick estimate and rate, nu_cosine,
// nu_theory, nu_shear, ratio, runs used; then every point's warnings.
void print_points(std::ostream& out, const std::vector<wa::CriticalForce>& points) {
  const std::string force = std::string(" (") + wetgran::units::kForceUnit + ")";
  const std::string rate = std::string(" (") + wetgran::units::kForceUnit + "/tau)";
  Table t({{"phi"}, {"eps"}, {"L"}, {"F_c" + force, Table::Align::Right}, {"reading"},
           {"F_c_ramp" + force, Table::Align::Right}, {"ramp rate" + rate, Table::Align::Right},
           {"nu_cosine", Table::Align::Right}, {"nu_theory", Table::Align::Right}, {"nu_shear", Table::Align::Right},
           {"nu_cosine/nu_shear", Table::Align::Right}, {"runs", Table::Align::Right}});
  for (const auto& c : points)
    t.add_row({sig(c.phi), sig(c.eps), sig(c.L), value_err(c.F_c, c.F_c_err), to_string(c.reading),
               value_err(c.F_c_ramp, c.F_c_ramp_err), sig(c.F_c_ramp_rate), value_err(c.nu_cosine, c.nu_cosine_err),
               value_err(c.nu_theory, c.nu_theory_err), value_err(c.nu_shear, c.nu_shear_err),
               value_err(c.ratio, c.ratio_err), std::to_string(c.runs_used)});
  t.print(out);
  for (const auto& c : points)
    for (const auto& w : c.warnings)
      out << "warning (phi " << sig(c.phi) << ", eps " << sig(c.eps) << ", L " << sig(c.L) << "): " << w << "\n";
}

int run_critical(Context& ctx, const CriticalOptions& o) {
  const nlohmann::json doc = ctx.api.get("/v1/critical-forces", point_query(o));
  std::vector<wa::CriticalForce> points;
  for (const auto& p : doc.at("points"))
    points.push_back(read_document<wa::CriticalForce>(p, "/v1/critical-forces", "a critical-force document",
                                                      [](const nlohmann::json& j) { return wa::critical_force_from_json(j); }));
  if (o.json || ctx.options.json)
    ctx.print_json(doc);
  else
    print_points(ctx.out, points);
  if (points.empty()) {
    ctx.err << "wgclient: no done cosine runs at this point (submit ramp runs: wgclient sweep --protocol cosine ...)\n";
    return kExitEmpty;
  }
  for (const auto& c : points)
    if (!c.has_F_c()) return kExitFailed;
  return kExitOk;
}

int run_universality(Context& ctx, const CriticalOptions& o) {
  Query q;
  q.add_if("L", o.L);
  add_run_selection_query(q, o.selection);
  const nlohmann::json doc = ctx.api.get("/v1/universality", q);
  const wa::Universality u = read_document<wa::Universality>(
      doc, "/v1/universality", "a universality document", [](const nlohmann::json& j) { return wa::universality_from_json(j); });
  if (o.json || ctx.options.json) {
    ctx.print_json(doc);
  } else {
    print_points(ctx.out, u.points);
    ctx.out << "B = " << value_err(u.B, u.B_err_scaled) << " (error " << u.B_err_shown << "; statistical "
            << sig(u.B_err) << ", chi2/dof " << sig(u.chi2_dof) << ", " << u.points_used
            << " sustained points; the paper: " << sig(u.B_paper) << " ± " << sig(u.B_paper_err) << ")\n";
    for (const auto& w : u.warnings) ctx.out << "warning: " << w << "\n";
  }
  if (u.points.empty()) {
    ctx.err << "wgclient: no done cosine runs" << (o.L ? " at this L" : "") << "\n";
    return kExitEmpty;
  }
  return std::isfinite(u.B) ? kExitOk : kExitFailed;
}

}  // namespace

Command add_critical(CLI::App& app) {
  auto o = std::make_shared<CriticalOptions>();
  CLI::App* cmd = app.add_subcommand("critical", "Critical force F_c and nu_cosine per point (cosine protocol)");
  add_point_option(*cmd, "phi", o->phi);
  add_point_option(*cmd, "eps", o->eps);
  add_point_option(*cmd, "L", o->L);
  add_run_selection_options(*cmd, o->selection);
  cmd->add_flag("--json", o->json, "print the daemon's JSON document");
  return {cmd, [o](Context& ctx) { return run_critical(ctx, *o); }};
}

Command add_universality(CLI::App& app) {
  auto o = std::make_shared<CriticalOptions>();
  CLI::App* cmd = app.add_subcommand("universality", "Every point with both protocols' nu, and B fitted");
  add_point_option(*cmd, "L", o->L);
  add_run_selection_options(*cmd, o->selection);
  cmd->add_flag("--json", o->json, "print the daemon's JSON document");
  return {cmd, [o](Context& ctx) { return run_universality(ctx, *o); }};
}

}  // namespace wgclient
