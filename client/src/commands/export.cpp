// wgclient export [--sweep ID] [run filters] [--per snapshot|run] [--format csv|jsonl] [--stripe-profiles]
// [analysis options] [-o FILE]: the tidy table of GET /v1/export (docs/api.md, Export), written as it arrives,
// byte for byte as the daemon sends it, to stdout or the file; with -o FILE also FILE.meta.json, the export's
// metadata document (format=json-meta: the selection, the options that decided `accepted`, the columns with
// their units). No rows: exit 4, as fit and list.
#include <memory>

#include "analysis_options.h"
#include "commands.h"
#include "run_filter.h"
#include "errors.h"
#include "exit_codes.h"
#include "export_stream.h"
#include "output_file.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wgclient {
namespace {

struct ExportOptions {
  RunFilter filter;
  std::optional<std::string> per, format, output;
  bool profiles = false;
  std::unique_ptr<wetgran::cli::ParameterOptions> analysis;  // the analysis-option table's options
};

// The query: the selector and layout as given, and every analysis option, given or the table's default, so
// that the daemon is told exactly what the user sees (as `wgclient fit` does).
Query export_query(const ExportOptions& o, const std::optional<std::string>& format) {
  Query q;
  add_run_filter_query(q, o.filter);
  q.add_if("per", o.per).add_if("format", format);
  if (o.profiles) q.add("stripe_profiles", "true");
  add_analysis_query(q, analysis_values(*o.analysis, {}));
  return q;
}

int run_export(Context& ctx, const ExportOptions& o) {
  // --json asks for JSON lines, the export's JSON form.
  std::optional<std::string> format = o.format;
  if (ctx.options.json) {
    if (format && *format != "jsonl") throw UsageError("--json and --format " + *format + " contradict each other");
    format = "jsonl";
  }
  const Query q = export_query(o, format);
  OutputFile file(o.output, ctx.out);
  const std::size_t rows = stream_export(ctx.api, q, format.value_or("csv") == "csv", file.stream());
  file.finish();
  if (o.output) {
    const std::string meta_path = *o.output + ".meta.json";
    OutputFile meta(meta_path, ctx.out);
    meta.stream() << ctx.api.get("/v1/export", export_query(o, std::string("json-meta"))).dump(2) << "\n";
    meta.finish();
    ctx.info("wrote the export (" + std::to_string(rows) + " rows, " + format.value_or("csv") + ") to " + *o.output +
             " and its metadata to " + meta_path);
  }
  if (rows == 0) {
    ctx.err << "wgclient: no rows: no done run matches the selection\n";
    return kExitEmpty;
  }
  return kExitOk;
}

}  // namespace

Command add_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "One table of the done runs of a sweep or a filter: a row per snapshot or per run, CSV or JSON lines");
  add_run_filter_options(*cmd, o->filter, "only done runs have rows (done, or leave it out)");
  cmd->add_option("--per", o->per, "snapshot (one row per snapshot, default) or run (one row per run)")
      ->check(CLI::IsMember({"snapshot", "run"}));
  cmd->add_option("--format", o->format, "csv (default) or jsonl (one JSON object per line)")
      ->check(CLI::IsMember({"csv", "jsonl"}));
  cmd->add_flag("--stripe-profiles", o->profiles,
                "add the stripe profiles v_y_0..v_y_9 and window_v_y_0..window_v_y_9 (per snapshot)");
  cmd->add_option("-o,--output", o->output,
                  "write to this file instead of stdout, and the export's metadata to FILE.meta.json");
  o->analysis = std::make_unique<wetgran::cli::ParameterOptions>(*cmd, wetgran::analysis_options(), "Analysis options");
  return {cmd, [o](Context& ctx) { return run_export(ctx, *o); }};
}

}  // namespace wgclient
