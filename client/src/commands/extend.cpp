// wgclient extend ID --strain S (a cosine run: --time T): the run that continues a done run's trajectory to a
// longer strain (POST /v1/runs/{id}/extend); prints the child's id, and on stderr the daemon's note when the
// strain is off the run's grid of snapshots (the snapshots respaced, computed from the start).
#include <memory>
#include <optional>

#include "commands.h"
#include "exit_codes.h"
#include "wait_report.h"

namespace wgclient {
namespace {

struct ExtendOptions {
  std::string id;
  std::optional<double> strain, time;
  std::optional<int> priority;
  bool wait = false;
};

int run_extend(Context& ctx, const ExtendOptions& o) {
  nlohmann::json body = nlohmann::json::object();
  if (o.strain) body["strain"] = *o.strain;
  if (o.time) body["time"] = *o.time;
  if (o.priority) body["priority"] = *o.priority;
  const auto r = ctx.api.post("/v1/runs/" + percent_encode(o.id) + "/extend", body);
  const std::string child = r.value("id", std::string());
  if (r.contains("extension_note")) ctx.info("wgclient: " + r["extension_note"].get<std::string>());
  if (!ctx.options.json)
    ctx.out << child << (r.value("reused", false) ? " (existing run, " + r.value("state", std::string()) + ")" : "")
            << std::endl;
  if (o.wait) return wait_and_report(ctx, {child});
  if (ctx.options.json) ctx.print_json(r);
  return kExitOk;
}

}  // namespace

Command add_extend(CLI::App& app) {
  auto o = std::make_shared<ExtendOptions>();
  CLI::App* cmd = app.add_subcommand(
      "extend", "Continue a done run to a longer strain (cosine runs: time), keeping its snapshot spacing when the "
      "strain is a whole number of spacings longer");
  cmd->add_option("id", o->id, "the done run to extend")->required();
  auto* strain = cmd->add_option("--strain", o->strain, "the strain the extended shear run ends at");
  auto* time = cmd->add_option("--time", o->time, "the time (tau) the extended cosine run ends at");
  strain->excludes(time);
  cmd->add_option("--priority", o->priority, "priority of the extended run, when it is queued");
  cmd->add_flag("--wait", o->wait, "show a progress bar until the extended run ends");
  cmd->callback([strain, time] {
    if (strain->count() + time->count() == 0) throw CLI::RequiredError("--strain or --time");
  });
  return {cmd, [o](Context& ctx) { return run_extend(ctx, *o); }};
}

}  // namespace wgclient
