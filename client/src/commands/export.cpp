// wgclient export [--sweep ID] [run filters] [--per snapshot|run] [--format csv|jsonl] [analysis options] [-o FILE]:
// the tidy table of GET /v1/export (docs/api.md, Export), written as it arrives, byte for byte as the daemon
// sends it, to stdout or the file.
#include <memory>

#include "analysis_options.h"
#include "commands.h"
#include "run_filter.h"
#include "errors.h"
#include "exit_codes.h"
#include "output_file.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wgclient {
namespace {

struct ExportOptions {
  RunFilter filter;
  std::optional<std::string> per, format, output;
  std::unique_ptr<wetgran::cli::ParameterOptions> analysis;  // the analysis-option table's options
};

// The query: the selector and layout as given, and every analysis option, given or the table's default, so
// that the daemon is told exactly what the user sees (as `wgclient fit` does).
Query export_query(const ExportOptions& o, const std::optional<std::string>& format) {
  Query q;
  add_run_filter_query(q, o.filter);
  q.add_if("per", o.per).add_if("format", format);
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
  std::ostream& out = file.stream();
  std::size_t bytes = 0;
  ctx.api.get_streamed("/v1/export", q, [&](std::string_view piece) {
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    bytes += piece.size();
  });
  file.finish();
  if (o.output) {
    ctx.info("wrote the export (" + std::to_string(bytes) + " bytes, " + format.value_or("csv") + ") to " +
             *o.output);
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
  cmd->add_option("-o,--output", o->output, "write to this file instead of stdout");
  o->analysis = std::make_unique<wetgran::cli::ParameterOptions>(*cmd, wetgran::analysis_options(), "Analysis options");
  return {cmd, [o](Context& ctx) { return run_export(ctx, *o); }};
}

}  // namespace wgclient
