// wgclient fetch ID [--format json|csv] [-o FILE]: a run's result (snapshots, summary); csv is the run's rows of
// the tidy export (GET /v1/export?run=ID&stripe_profiles=true: the columns of docs/api.md, Export, one row per
// snapshot, with the stripe profiles), so that one column layout serves both commands.
#include <memory>

#include "commands.h"
#include "errors.h"
#include "exit_codes.h"
#include "export_stream.h"
#include "output_file.h"

namespace wgclient {
namespace {

struct FetchOptions {
  std::string id;
  std::optional<std::string> format;
  std::optional<std::string> output;
};

int fetch_csv(Context& ctx, const FetchOptions& o) {
  Query q;
  q.add("run", o.id).add("stripe_profiles", "true");
  OutputFile file(o.output, ctx.out);
  const std::size_t rows = stream_export(ctx.api, q, true, file.stream());
  file.finish();
  if (rows == 0) {
    const nlohmann::json run = ctx.api.get("/v1/runs/" + percent_encode(o.id));
    ctx.err << "wgclient: run " << o.id << " is " << run.value("state", std::string("?"))
            << ": only a done run has rows\n";
    return kExitFailed;
  }
  if (o.output) ctx.info("wrote run " + o.id + " (" + std::to_string(rows) + " snapshots, csv) to " + *o.output);
  return kExitOk;
}

int run_fetch(Context& ctx, const FetchOptions& o) {
  const std::string format = o.format.value_or("json");
  if (ctx.options.json && format != "json") throw UsageError("--json and --format " + format + " contradict each other");
  if (format == "csv") return fetch_csv(ctx, o);
  const nlohmann::json result = ctx.api.get("/v1/runs/" + percent_encode(o.id) + "/result");
  OutputFile file(o.output, ctx.out);
  file.stream() << result.dump(2) << "\n";
  file.finish();
  const std::size_t rows = result.value("snapshots", nlohmann::json::array()).size();
  if (o.output) ctx.info("wrote run " + o.id + " (" + std::to_string(rows) + " snapshots, json) to " + *o.output);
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
  cmd->add_option("--format", o->format,
                  "json (the result document, default) or csv (the run's rows of wgclient export --stripe-profiles)")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->add_option("-o,--output", o->output, "write to this file instead of stdout");
  return {cmd, [o](Context& ctx) { return run_fetch(ctx, *o); }};
}

}  // namespace wgclient
