// wgclient sweep: a grid of runs (POST /v1/sweeps), from options with lists and ranges, or a JSON file
// (options given next to --file override its fields). The grid options are the grid parameters of every
// protocol (sweep_grid.h); --protocol chooses which apply. Prints the sweep id.
#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "engine_options.h"
#include "errors.h"
#include "exit_codes.h"
#include "range_list.h"
#include "status_view.h"
#include "wait_report.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/sweep_grid.h"

namespace wgclient {
namespace {

struct SweepOptions {
  std::map<std::string, std::optional<std::string>> grid;  // grid parameter -> its option's text
  std::optional<std::string> seeds, file;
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

nlohmann::json one_or_list(const nlohmann::json& list) { return list.size() == 1 ? list[0] : list; }

// The protocol's required grid parameters must be there; the grid options of another protocol must not
// (the daemon would refuse them too; here the message names the options).
void check_grid(const nlohmann::json& body, const SweepOptions& o) {
  const wetgran::Parameter& protocol_parameter = wetgran::run_parameter("protocol");
  std::string name = protocol_parameter.default_value.get<std::string>();
  if (auto it = body.find("protocol"); it != body.end()) {
    const auto& words = protocol_parameter.words;
    if (!it->is_string() || std::find(words.begin(), words.end(), it->get<std::string>()) == words.end())
      return;  // the daemon names the allowed protocols
    name = it->get<std::string>();
  }
  const auto& own = wetgran::sweep_grid_parameters(wetgran::protocol_from_string(name));
  std::string options;
  for (const auto& g : own) options += (options.empty() ? "" : ", ") + wetgran::run_parameter(g).cli_flag();
  for (const auto& [g, text] : o.grid)
    if (text && std::find(own.begin(), own.end(), g) == own.end())
      throw UsageError(wetgran::run_parameter(g).cli_flag() + ": not a parameter of protocol " + name +
                       " (its grid options: " + options + ")");
  for (const auto& g : own) {
    const wetgran::Parameter& p = wetgran::run_parameter(g);
    if (p.required() && !body.contains(g))
      throw UsageError("sweep" + (name == protocol_parameter.default_value ? "" : " --protocol " + name) + " needs " +
                       p.cli_flag() + " (or a --file that has \"" + g + "\")");
  }
}

int run_sweep(Context& ctx, const SweepOptions& o) {
  nlohmann::json body = o.file ? read_file(*o.file) : nlohmann::json::object();
  for (const auto& [g, text] : o.grid) {
    if (!text) continue;
    const wetgran::Parameter& p = wetgran::run_parameter(g);
    body[g] = one_or_list(parse_value_list(*text, p.cli_flag(), p.words));
  }
  if (o.seeds) body["seeds"] = parse_seeds(*o.seeds);
  apply_engine_options(o.engine, body);
  check_grid(body, o);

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
  const std::string grid_group = "Grid (each a value, a list 0.7,0.74 or a range start:stop:step, stop included)";
  std::vector<std::string> skip = {"seed"};
  for (const auto& g : wetgran::sweep_grid_parameters_all()) {
    const wetgran::Parameter& p = wetgran::run_parameter(g);
    const std::string of = p.protocol.empty() ? "" : "; protocol " + p.protocol + " only";
    const auto& d = p.default_value;
    const std::string given = p.required() ? "required"
                              : d.is_number() ? "default " + wetgran::format_number(d.get<double>())
                              : "default " + (d.is_string() ? d.get<std::string>() : d.dump());
    const std::string help = p.meaning + " (" + (p.unit.empty() ? "" : p.unit + "; ") + given + of + ")";
    cmd->add_option(p.cli_flag(), o->grid[g], help)
        ->type_name("LIST")
        ->group(grid_group);
    skip.push_back(g);
  }
  cmd->add_option("--seeds", o->seeds, "N (seeds 1..N, default 1) or a list/range of seeds: 1,2,5 or 1:8")
      ->group(grid_group);
  cmd->add_option("--file", o->file,
                  "JSON request {protocol, phi, eps, shear_rate, force_amplitude or stress, L, seeds, ...options} (options "
                  "override it)");
  add_engine_options(*cmd, o->engine, skip, false);
  cmd->add_flag("--wait", o->wait, "show a progress bar until every run ends; exit 1 if any did not end done");
  return {cmd, [o](Context& ctx) { return run_sweep(ctx, *o); }};
}

}  // namespace wgclient
