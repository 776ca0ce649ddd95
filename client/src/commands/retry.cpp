// wgclient retry ID...: requeues failed or cancelled runs (POST /v1/runs/{id}/retry); a sweep id requeues the
// sweep's failed and cancelled runs (POST /v1/sweeps/{id}/retry).
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "wait_report.h"

namespace wgclient {
namespace {

struct RetryOptions {
  std::vector<std::string> ids;
  bool wait = false;
};

int run_retry(Context& ctx, const RetryOptions& o) {
  nlohmann::json docs = nlohmann::json::array();
  for (const auto& id : o.ids) {
    if (is_run_id(id)) {
      const auto r = ctx.api.post_empty("/v1/runs/" + percent_encode(id) + "/retry");
      docs.push_back(r);
      if (!ctx.options.json) ctx.out << id << " " << r.value("state", std::string("queued")) << std::endl;
      continue;
    }
    const auto r = ctx.api.post_empty("/v1/sweeps/" + percent_encode(id) + "/retry");
    docs.push_back(r);
    if (!ctx.options.json) ctx.out << id << " " << r.value("changed", 0) << " runs queued again" << std::endl;
  }
  if (o.wait) return wait_and_report(ctx, o.ids);
  if (ctx.options.json) ctx.print_json(docs.size() == 1 ? docs[0] : docs);
  return kExitOk;
}

}  // namespace

Command add_retry(CLI::App& app) {
  auto o = std::make_shared<RetryOptions>();
  CLI::App* cmd = app.add_subcommand("retry", "Queue failed or cancelled runs again (a sweep id: all its failed and cancelled runs)");
  cmd->add_option("ids", o->ids, "run or sweep ids")->required();
  cmd->add_flag("--wait", o->wait, "show a progress bar until the runs end");
  return {cmd, [o](Context& ctx) { return run_retry(ctx, *o); }};
}

}  // namespace wgclient
