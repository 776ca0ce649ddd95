// wgclient list [--state S] [--protocol P] [--limit N] [filters]: runs in submission order (GET /v1/runs, following
// the cursor); --sweeps lists sweeps instead.
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "run_status.h"
#include "status_view.h"
#include "wetgran/parameters/run_parameters.h"

namespace wgclient {
namespace {

struct ListOptions {
  std::optional<std::string> state, protocol, sweep;
  std::optional<double> phi, eps, L, shear_rate;
  int limit = 100;
  bool sweeps = false;
};

int run_list(Context& ctx, const ListOptions& o) {
  nlohmann::json items;
  std::vector<Status> rows;
  if (o.sweeps) {
    items = ctx.api.get_pages("/v1/sweeps", "sweeps", Query(), o.limit);
    for (const auto& s : items) rows.push_back(status_of_sweep(s, now_unix()));
  } else {
    Query q;
    q.add_if("state", o.state).add_if("protocol", o.protocol);
    q.add_if("phi", o.phi).add_if("eps", o.eps).add_if("L", o.L);
    q.add_if("shear_rate", o.shear_rate).add_if("sweep", o.sweep);
    items = ctx.api.get_pages("/v1/runs", "runs", q, o.limit);
    for (const auto& r : items) rows.push_back(status_of_run(r));
  }
  if (ctx.options.json) ctx.print_json(items);
  else if (!rows.empty()) ctx.out << (o.sweeps ? sweep_table(rows, false) : run_table(rows, false)).str();
  if (!rows.empty()) return kExitOk;
  ctx.err << "wgclient: " << (o.sweeps ? "no sweeps" : "no runs match") << "\n";
  return kExitEmpty;
}

}  // namespace

Command add_list(CLI::App& app) {
  auto o = std::make_shared<ListOptions>();
  CLI::App* cmd = app.add_subcommand("list", "List runs (or sweeps) in submission order");
  cmd->add_option("--state", o->state, "only runs in this state")
      ->check(CLI::IsMember({"queued", "running", "done", "failed", "cancelled"}));
  const wetgran::Parameter& protocol = wetgran::run_parameter("protocol");
  cmd->add_option(protocol.cli_flag(), o->protocol, "only runs of this protocol")->check(CLI::IsMember(protocol.words));
  cmd->add_option("--phi", o->phi, "only runs at this phi");
  cmd->add_option("--eps", o->eps, "only runs at this eps");
  cmd->add_option("--L", o->L, "only runs at this L");
  cmd->add_option("--shear-rate", o->shear_rate, "only shear runs at this shear rate");
  cmd->add_option("--sweep", o->sweep, "only runs of this sweep");
  cmd->add_option("--limit", o->limit, "at most this many")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_flag("--sweeps", o->sweeps, "list sweeps instead of runs");
  return {cmd, [o](Context& ctx) { return run_list(ctx, *o); }};
}

}  // namespace wgclient
