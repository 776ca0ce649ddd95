// wgclient fetch ID [--format json|csv] [-o FILE]: a run's result (snapshots, summary).
#include <memory>

#include "commands.h"
#include "errors.h"
#include "exit_codes.h"
#include "output_file.h"
#include "result_csv.h"

namespace wgclient {
namespace {

struct FetchOptions {
  std::string id;
  std::optional<std::string> format;
  std::optional<std::string> output;
};

int run_fetch(Context& ctx, const FetchOptions& o) {
  const std::string format = o.format.value_or("json");
  if (ctx.options.json && format != "json") throw UsageError("--json and --format " + format + " contradict each other");
  const nlohmann::json result = ctx.api.get("/v1/runs/" + percent_encode(o.id) + "/result");

  OutputFile file(o.output, ctx.out);
  std::ostream& out = file.stream();
  std::size_t rows = 0;
  if (format == "csv") {
    rows = write_result_csv(out, result);
  } else {
    out << result.dump(2) << "\n";
    rows = result.value("snapshots", nlohmann::json::array()).size();
  }
  file.finish();
  if (o.output) {
    ctx.info("wrote run " + o.id + " (" + std::to_string(rows) + " snapshots, " + format + ") to " + *o.output);
  }
  if (result.value("status", std::string("ok")) != "ok")
    ctx.info("note: run " + o.id + " has status " + result.value("status", std::string()) +
             (result.contains("error") ? ": " + result["error"].dump() : std::string()));
  return kExitOk;
}

}  // namespace

Command add_fetch(CLI::App& app) {
  auto o = std::make_shared<FetchOptions>();
  CLI::App* cmd = app.add_subcommand("fetch", "A run's result: snapshots and summary, as JSON or CSV");
  cmd->add_option("id", o->id, "run id")->required();
  cmd->add_option("--format", o->format, "json (the result document, default) or csv (one row per snapshot)")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->add_option("-o,--output", o->output, "write to this file instead of stdout");
  return {cmd, [o](Context& ctx) { return run_fetch(ctx, *o); }};
}

}  // namespace wgclient
