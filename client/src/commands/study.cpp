// wgclient study create|status|wait|list|cancel: a study to a target precision of sigma_a, or a bracket of
// F_c (--kind critical-force), within a CPU budget (POST/GET/DELETE /v1/studies; docs/client.md, Studies).
// create takes the point and the run options as `submit` does (without --shear-rate and --seed: the study
// chooses them), the target, the budget, an optional starting design and, for sigma_a, the uniform-shear
// filter's options; it prints the study id.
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
#include "study_view.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/study_state.h"

namespace wgclient {
namespace {

constexpr std::chrono::milliseconds kStudyWaitPoll{1000};

struct StudyOptions {
  EngineOptions engine;
  std::unique_ptr<wetgran::cli::ParameterOptions> analysis;
  std::optional<double> rel_err, abs_err, budget;
  std::optional<std::string> shear_rates;
  std::optional<int> seeds_per_rate;
  std::string kind = "sigma-a";
  // critical-force: the target width, the seeds at the bracket's ends and the ramps and first hold.
  std::optional<double> target_width, ramp_force_start, ramp_time, hold_time, hold_ramp_time;
  std::optional<int> seeds;
  bool wait = false;
  std::string id;
};

int report(Context& ctx, const nlohmann::json& s) {
  if (ctx.options.json) {
    ctx.print_json(s);
  } else {
    ctx.out << study_progress_line(s) << "\n" << survival_table(s);
    if (!s.value("reason", std::string()).empty()) ctx.out << "  " << s["reason"].get<std::string>() << "\n";
  }
  const auto state = wetgran::kStudyStateNames.find(s.value("state", std::string()));
  return state == wetgran::StudyState::Running || state == wetgran::StudyState::Met ? kExitOk : kExitFailed;
}

int submit_and_report(Context& ctx, const StudyOptions& o, const nlohmann::json& body);

// Every study, page by page.
int list_studies(Context& ctx) {
  nlohmann::json all = nlohmann::json::array();
  std::string cursor;
  do {
    const nlohmann::json page =
        ctx.api.get("/v1/studies?limit=1000" + (cursor.empty() ? std::string() : "&cursor=" + percent_encode(cursor)));
    for (const auto& s : page["studies"]) all.push_back(s);
    cursor = page["next_cursor"].is_string() ? page["next_cursor"].get<std::string>() : std::string();
  } while (!cursor.empty());
  if (ctx.options.json) ctx.print_json(all);
  else
    for (const auto& s : all) ctx.out << study_progress_line(s) << "\n";
  return kExitOk;
}

int wait_study(Context& ctx, const std::string& id) {
  std::string last;
  for (;;) {
    const nlohmann::json s = ctx.api.get("/v1/studies/" + percent_encode(id));
    const std::string line = study_progress_line(s);
    if (line != last && !ctx.options.json) ctx.info(line);
    last = line;
    const char* running = to_string(wetgran::StudyState::Running);
    if (s.value("state", running) != running) return report(ctx, s);
    std::this_thread::sleep_for(kStudyWaitPoll);
  }
}

// The body of a critical-force study: the point, the target width and the design as given.
nlohmann::json critical_body(StudyOptions& o, nlohmann::json point) {
  if (o.rel_err || o.abs_err || o.shear_rates || o.seeds_per_rate)
    throw UsageError("study create --kind critical-force takes --target-width, --seeds and the ramp and hold "
                     "options, not the sigma_a study's --target-rel-err, --target-abs-err, --shear-rates, "
                     "--seeds-per-rate");
  nlohmann::json body = {{"kind", "critical_force"}, {"point", std::move(point)}, {"budget", {{"cpu_seconds", *o.budget}}}};
  if (o.target_width) body["target"] = {{"bracket_rel_width", *o.target_width}};
  nlohmann::json design = nlohmann::json::object();
  if (o.seeds) design["seeds"] = *o.seeds;
  if (o.ramp_force_start) design["ramp_force_start"] = *o.ramp_force_start;
  if (o.ramp_time) design["ramp_time"] = *o.ramp_time;
  if (o.hold_time) design["hold_time"] = *o.hold_time;
  if (o.hold_ramp_time) design["hold_ramp_time"] = *o.hold_ramp_time;
  if (!design.empty()) body["design"] = design;
  return body;
}

int run_create(Context& ctx, StudyOptions& o) {
  if (!o.budget) throw UsageError("study create needs --budget-cpu SECONDS");
  if (o.kind == "critical-force") {
    nlohmann::json point = nlohmann::json::object();
    apply_engine_options(o.engine, point);
    nlohmann::json priority;
    if (auto p = point.find("priority"); p != point.end()) {
      priority = *p;
      point.erase(p);
    }
    nlohmann::json body = critical_body(o, std::move(point));
    if (!priority.is_null()) body["priority"] = priority;
    return submit_and_report(ctx, o, body);
  }
  if (o.target_width || o.seeds || o.ramp_force_start || o.ramp_time || o.hold_time || o.hold_ramp_time)
    throw UsageError("--target-width, --seeds, --ramp-force-start, --ramp-time, --hold-time and --hold-ramp-time "
                     "are options of --kind critical-force");
  if (o.rel_err.has_value() == o.abs_err.has_value())
    throw UsageError("study create needs one of --target-rel-err, --target-abs-err");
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
  return submit_and_report(ctx, o, body);
}

int submit_and_report(Context& ctx, const StudyOptions& o, const nlohmann::json& body) {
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
  CLI::App* cmd = app.add_subcommand(
      "study", "sigma_a at one point to a target precision, or the bracket of F_c, within a CPU budget");
  cmd->require_subcommand(1);
  auto* create = cmd->add_subcommand("create", "Start a study; prints its id");
  // The study chooses the shear rates and seeds, and a critical-force study the forces and times.
  add_engine_options(*create, o->engine,
                     {"shear_rate", "seed", "protocol", "force_amplitude", "force_start", "ramp_time", "time", "time_skip"},
                     false);
  create->add_option("--kind", o->kind, "sigma-a (default) or critical-force")
      ->check(CLI::IsMember({"sigma-a", "critical-force"}));
  create->add_option("--target-width", o->target_width,
                     "critical-force: the bracket's relative width to reach (default 0.1)");
  create->add_option("--seeds", o->seeds, "critical-force: seeds at each end of the final bracket (default 3)");
  create->add_option("--ramp-force-start", o->ramp_force_start,
                     "critical-force: the range ramp's start force, from which every held run ramps down (F_c)");
  create->add_option("--ramp-time", o->ramp_time, "critical-force: the range ramp's length (tau)");
  create->add_option("--hold-time", o->hold_time, "critical-force: the first hold (tau); later holds double it");
  create->add_option("--hold-ramp-time", o->hold_ramp_time, "critical-force: each held run's ramp (tau)");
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
  auto* list = cmd->add_subcommand("list", "One progress line per study, oldest first");
  auto* cancel = cmd->add_subcommand("cancel", "End the study and cancel its runs that nothing else shares");
  cancel->add_option("id", o->id, "study id")->required();
  return {cmd, [o, create, status, wait, list, cancel](Context& ctx) {
            if (create->parsed()) return run_create(ctx, *o);
            if (list->parsed()) return list_studies(ctx);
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
