// wgclient submit: one run (POST /v1/runs). Prints its id; --wait follows it to the end.
#include <memory>

#include "commands.h"
#include "engine_options.h"
#include "exit_codes.h"
#include "wait_report.h"

namespace wgclient {
namespace {

struct SubmitOptions {
  EngineOptions engine;
  bool wait = false;
};

int run_submit(Context& ctx, const SubmitOptions& o) {
  nlohmann::json body = nlohmann::json::object();
  apply_engine_options(o.engine, body);
  const nlohmann::json run = ctx.api.post("/v1/runs", body);
  const std::string id = run.value("id", std::string());
  if (!o.wait && ctx.options.json) {
    ctx.print_json(run);
    return kExitOk;
  }
  if (!ctx.options.json) ctx.out << id << std::endl;
  if (run.value("deduplicated", false))
    ctx.info("run " + id + " already exists (" + run.value("state", std::string("?")) + "): reusing it");
  else
    ctx.info("run " + id + " queued");
  return o.wait ? wait_and_report(ctx, {id}) : kExitOk;
}

}  // namespace

Command add_submit(CLI::App& app) {
  auto o = std::make_shared<SubmitOptions>();
  CLI::App* cmd = app.add_subcommand("submit", "Submit one run; prints its id");
  add_engine_options(*cmd, o->engine, {}, true);
  cmd->add_flag("--wait", o->wait, "show a progress bar until the run ends; exit 1 unless it ends done");
  return {cmd, [o](Context& ctx) { return run_submit(ctx, *o); }};
}

}  // namespace wgclient
