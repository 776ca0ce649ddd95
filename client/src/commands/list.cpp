// wgclient list [--state S] [--protocol P] [--limit N] [filters]: runs in submission order (GET /v1/runs, following
// the cursor); --sweeps lists sweeps instead.
#include <memory>

#include "commands.h"
#include "run_filter.h"
#include "exit_codes.h"
#include "run_status.h"
#include "status_view.h"

namespace wgclient {
namespace {

struct ListOptions {
  RunFilter filter;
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
    add_run_filter_query(q, o.filter);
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
  add_run_filter_options(*cmd, o->filter, "only runs in this state");
  cmd->add_option("--limit", o->limit, "at most this many")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_flag("--sweeps", o->sweeps, "list sweeps instead of runs");
  return {cmd, [o](Context& ctx) { return run_list(ctx, *o); }};
}

}  // namespace wgclient
