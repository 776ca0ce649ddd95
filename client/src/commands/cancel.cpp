// wgclient cancel ID...: cancels queued or running runs (DELETE /v1/runs/{id}); a sweep id cancels
// the sweep's runs that are still queued or running (DELETE /v1/sweeps/{id}).
#include <memory>

#include "commands.h"
#include "error_report.h"
#include "exit_codes.h"
#include "wetgran/run/run_state.h"

namespace wgclient {
namespace {

struct CancelOptions {
  std::vector<std::string> ids;
};

int run_cancel(Context& ctx, const CancelOptions& o) {
  int rc = kExitOk;
  nlohmann::json docs = nlohmann::json::array();
  for (const auto& id : o.ids) {
    try {
      if (is_run_id(id)) {
        const auto r = ctx.api.del("/v1/runs/" + id);
        docs.push_back(r);
        if (!ctx.options.json) ctx.out << id << " " << r.value("state", std::string(to_string(wetgran::RunState::Cancelled))) << "\n";
        continue;
      }
      const auto r = ctx.api.del("/v1/sweeps/" + percent_encode(id));
      docs.push_back(r);
      const int cancelled = r.value("changed", 0);
      if (!ctx.options.json) ctx.out << id << " " << cancelled << " runs cancelled\n";
    } catch (const ServerError& e) {
      print_server_error(ctx.err, e);
      rc = kExitFailed;
    }
  }
  if (ctx.options.json) ctx.print_json(docs);
  return rc;
}

}  // namespace

Command add_cancel(CLI::App& app) {
  auto o = std::make_shared<CancelOptions>();
  CLI::App* cmd = app.add_subcommand("cancel", "Cancel queued or running runs (a sweep id: all its unfinished runs)");
  cmd->add_option("ids", o->ids, "run or sweep ids")->required();
  return {cmd, [o](Context& ctx) { return run_cancel(ctx, *o); }};
}

}  // namespace wgclient
