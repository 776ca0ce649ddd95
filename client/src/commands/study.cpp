// wgclient study create|status|wait|cancel: a study to a target precision of sigma_a within a CPU budget
// (POST/GET/DELETE /v1/studies; docs/client.md, Studies). create takes the point and the run options as
// `submit` does (without --shear-rate and --seed: the study chooses them), the target, the budget, an
// optional starting design and the uniform-shear filter's options; it prints the study id.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "commands.h"
#include "engine_options.h"
#include "errors.h"
#include "exit_codes.h"
#include "range_list.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/parameters/analysis_options.h"

namespace wgclient {
namespace {

constexpr std::chrono::milliseconds kStudyWaitPoll{1000};

struct StudyOptions {
  EngineOptions engine;
  std::unique_ptr<wetgran::cli::ParameterOptions> analysis;
  std::optional<double> rel_err, abs_err, budget;
  std::optional<std::string> shear_rates;
  std::optional<int> seeds_per_rate;
  bool wait = false;
  std::string id;
};

std::string num(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

// "st1 running  sigma_a 0.1023 +- 0.0031 (target 0.0020)  cpu 41.2 of 600 s  (to target ~310 s)  12 runs"
std::string progress_line(const nlohmann::json& s) {
  std::string line = s.value("id", std::string()) + " " + s.value("state", std::string()) + "  sigma_a " +
                     num(s["sigma_a"]) + " +- " + num(s["sigma_a_err"]) + " (target " + num(s["target_err"]) +
                     ")  cpu " + num(s["cpu_spent"]) + " of " + num(s["budget_cpu_seconds"]) + " s";
  if (s.value("state", "") == "running" && s["projected_cpu_to_target"].is_number())
    line += "  (to target ~" + num(s["projected_cpu_to_target"]) + " s)";
  if (s.contains("runs")) line += "  " + std::to_string(s["runs"].size()) + " runs";
  return line;
}

int report(Context& ctx, const nlohmann::json& s) {
  if (ctx.options.json) {
    ctx.print_json(s);
  } else {
    ctx.out << progress_line(s) << "\n";
    if (!s.value("reason", std::string()).empty()) ctx.out << "  " << s["reason"].get<std::string>() << "\n";
  }
  const std::string state = s.value("state", std::string());
  return state == "running" || state == "met" ? kExitOk : kExitFailed;
}

int wait_study(Context& ctx, const std::string& id) {
  std::string last;
  for (;;) {
    const nlohmann::json s = ctx.api.get("/v1/studies/" + percent_encode(id));
    const std::string line = progress_line(s);
    if (line != last && !ctx.options.json) ctx.info(line);
    last = line;
    if (s.value("state", "running") != "running") return report(ctx, s);
    std::this_thread::sleep_for(kStudyWaitPoll);
  }
}

int run_create(Context& ctx, StudyOptions& o) {
  if (o.rel_err.has_value() == o.abs_err.has_value())
    throw UsageError("study create needs one of --target-rel-err, --target-abs-err");
  if (!o.budget) throw UsageError("study create needs --budget-cpu SECONDS");
  nlohmann::json point = nlohmann::json::object();
  apply_engine_options(o.engine, point);
  nlohmann::json body;
  if (auto p = point.find("priority"); p != point.end()) {
    body["priority"] = *p;
    point.erase(p);
  }
  body["point"] = point;
  body["target"] = o.rel_err ? nlohmann::json{{"sigma_a_rel_err", *o.rel_err}} : nlohmann::json{{"sigma_a_abs_err", *o.abs_err}};
  body["budget"] = {{"cpu_seconds", *o.budget}};
  nlohmann::json design = nlohmann::json::object();
  if (o.shear_rates) {
    nlohmann::json rates = parse_value_list(*o.shear_rates, "--shear-rates", {});
    design["shear_rates"] = rates.is_array() ? rates : nlohmann::json::array({rates});
  }
  if (o.seeds_per_rate) design["seeds_per_rate"] = *o.seeds_per_rate;
  if (!design.empty()) body["design"] = design;
  try {
    const nlohmann::json analysis = o.analysis->given();
    if (!analysis.empty()) body["analysis"] = analysis;
  } catch (const wetgran::ValidationError& e) {
    throw UsageError(std::string("--") + e.field() + ": " + e.detail() + " (allowed: " + e.allowed() + ")");
  }
  const nlohmann::json s = ctx.api.post("/v1/studies", body);
  const std::string id = s.value("id", std::string());
  if (!o.wait && ctx.options.json) {
    ctx.print_json(s);
    return kExitOk;
  }
  if (!ctx.options.json) ctx.out << id << std::endl;
  ctx.info("study " + id + ": " + std::to_string(s["runs"].size()) + " starting runs");
  return o.wait ? wait_study(ctx, id) : kExitOk;
}

}  // namespace

Command add_study(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = app.add_subcommand("study", "sigma_a at one point to a target precision within a CPU budget");
  cmd->require_subcommand(1);
  auto* create = cmd->add_subcommand("create", "Start a study; prints its id");
  add_engine_options(*create, o->engine, {"shear_rate", "seed", "protocol"}, false);
  create->add_option("--target-rel-err", o->rel_err, "target error of sigma_a relative to |sigma_a|, e.g. 0.02");
  create->add_option("--target-abs-err", o->abs_err, "target error of sigma_a (F_c/D)");
  create->add_option("--budget-cpu", o->budget, "CPU seconds the study may spend")->required();
  create->add_option("--shear-rates", o->shear_rates, "the starting design's shear rates (default 0.02,0.05,0.1)")
      ->type_name("LIST");
  create->add_option("--seeds-per-rate", o->seeds_per_rate, "the starting design's seeds per rate (default 3)");
  o->analysis = std::make_unique<wetgran::cli::ParameterOptions>(*create, wetgran::analysis_options(), "Analysis",
                                                                 std::vector<std::string>{"bootstrap", "skip_sparse"});
  create->add_flag("--wait", o->wait, "print a progress line until the study ends; exit 1 unless it is met");
  auto* status = cmd->add_subcommand("status", "The study's state, sigma_a +- err now, CPU spent and the last reason");
  status->add_option("id", o->id, "study id")->required();
  auto* wait = cmd->add_subcommand("wait", "Print a progress line until the study ends; exit 1 unless it is met");
  wait->add_option("id", o->id, "study id")->required();
  auto* cancel = cmd->add_subcommand("cancel", "End the study and cancel its runs that nothing else shares");
  cancel->add_option("id", o->id, "study id")->required();
  return {cmd, [o, create, status, wait, cancel](Context& ctx) {
            if (create->parsed()) return run_create(ctx, *o);
            if (status->parsed()) return report(ctx, ctx.api.get("/v1/studies/" + percent_encode(o->id)));
            if (wait->parsed()) return wait_study(ctx, o->id);
            (void)cancel;
            const nlohmann::json r = ctx.api.del("/v1/studies/" + percent_encode(o->id));
            if (ctx.options.json) ctx.print_json(r);
            else ctx.out << o->id << " cancelled: " << r.value("changed", 0) << " runs cancelled, "
                         << r.value("shared", 0) << " kept (shared)\n";
            return kExitOk;
          }};
}

}  // namespace wgclient
