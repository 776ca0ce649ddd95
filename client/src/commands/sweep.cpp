// wgclient sweep: a grid of runs (POST /v1/sweeps), from options with lists and ranges, or a JSON file
// (options given next to --file override its fields). Prints the sweep id.
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "engine_options.h"
#include "errors.h"
#include "exit_codes.h"
#include "range_list.h"
#include "status_view.h"
#include "wait_report.h"

namespace wgclient {
namespace {

struct SweepOptions {
  std::optional<std::string> phi, eps, shear_rate, L, seeds, file;
  EngineOptions engine;
  bool wait = false;
};

nlohmann::json read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError("--file " + path + ": cannot read it");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw UsageError("--file " + path + ": not a JSON object like {\"phi\": [0.7, 0.78], \"eps\": 0.05, ...}");
  return j;
}

nlohmann::json list_json(const std::vector<double>& v) {
  return v.size() == 1 ? nlohmann::json(v[0]) : nlohmann::json(v);
}

int run_sweep(Context& ctx, const SweepOptions& o) {
  nlohmann::json body = o.file ? read_file(*o.file) : nlohmann::json::object();
  if (o.phi) body["phi"] = list_json(parse_number_list(*o.phi, "--phi"));
  if (o.eps) body["eps"] = list_json(parse_number_list(*o.eps, "--eps"));
  if (o.shear_rate) body["shear_rate"] = list_json(parse_number_list(*o.shear_rate, "--shear-rate"));
  if (o.L) body["L"] = list_json(parse_number_list(*o.L, "--L"));
  if (o.seeds) body["seeds"] = parse_seeds(*o.seeds);
  apply_engine_options(o.engine, body);
  for (const char* k : {"phi", "eps", "shear_rate"})
    if (!body.contains(k))
      throw UsageError(std::string("sweep needs --") + (std::string(k) == "shear_rate" ? "shear-rate" : k) +
                       " (or a --file that has \"" + k + "\")");

  const nlohmann::json sweep = ctx.api.post("/v1/sweeps", body);
  const std::string id = sweep.value("id", std::string());
  if (!o.wait && ctx.options.json) {
    ctx.print_json(sweep);
    return kExitOk;
  }
  if (!ctx.options.json) ctx.out << id << std::endl;
  ctx.info("sweep " + id + ": " + std::to_string(sweep.value("total", 0)) + " runs (" +
           std::to_string(sweep.value("created_runs", 0)) + " new, " +
           std::to_string(sweep.value("deduplicated_runs", 0)) + " already stored)  " +
           grid_summary(sweep.value("request", nlohmann::json::object())));
  return o.wait ? wait_and_report(ctx, {id}) : kExitOk;
}

}  // namespace

Command add_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Submit a grid of runs; prints the sweep id");
  cmd->add_option("--phi", o->phi, "packing fractions: 0.7,0.74 or start:stop:step (stop included)");
  cmd->add_option("--eps", o->eps, "capillary energies (list or range)");
  cmd->add_option("--shear-rate", o->shear_rate, "shear rates (list or range)");
  cmd->add_option("--L", o->L, "box sides (list or range; default 20)");
  cmd->add_option("--seeds", o->seeds, "N (seeds 1..N, default 1) or a list/range of seeds: 1,2,5 or 1:8");
  cmd->add_option("--file", o->file, "JSON request {phi, eps, shear_rate, L, seeds, ...options} (options override it)");
  add_engine_options(*cmd, o->engine, {"phi", "eps", "shear_rate", "L", "seed"}, false);
  cmd->add_flag("--wait", o->wait, "show a progress bar until every run ends; exit 1 if any did not end done");
  return {cmd, [o](Context& ctx) { return run_sweep(ctx, *o); }};
}

}  // namespace wgclient
