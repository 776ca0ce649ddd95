// wgsim: one run without a server. `wgsim [options] --out result.json`, `wgsim --job job.json --out
// result.json` (the worker entry point, also under Slurm), `wgsim fit FILE...` (analysis, fit_command.cpp).
// Exit codes (wetgran/exit_codes.h, docs/exit-codes.md): 0 ok, 1 the run failed (the result file says why),
// 2 bad usage or parameter, 3 cancelled. With --checkpoint the run's state is kept in a file that --resume
// continues from (checkpoint_file.h; docs/engine.md, Checkpoints); with --final-checkpoint a run that reaches its
// end keeps its final state, which a longer run that extends it continues from with --continue-from and
// --parent-job (docs/engine.md, Extending a run).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "checkpoint_file.h"
#include "provenance.h"
#include "fit_command.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/cli/unknown_arguments.h"
#include "wetgran/parameters/defaults_document.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/engine.h"
#include "wetgran/exit_codes.h"
#include "wetgran/run/stored_result.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/units.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void draw_bar(double fraction, double wall) {
  const int width = 40, filled = static_cast<int>(fraction * width);
  const double eta = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %6.1fs  ETA %6.1fs", filled, "########################################",
               width - filled, "", 100 * fraction, wall, eta);
  std::fflush(stderr);
}

// wgsim parameters [--json]: the parameter tables and the protocol presets, as Markdown tables
// (docs/result-format.md and docs/analysis.md hold this output) or as the GET /v1/defaults document.
int wgsim_parameters_main(int argc, char** argv) {
  CLI::App app{"wgsim parameters: every run parameter, protocol preset and analysis option", "wgsim parameters"};
  bool json = false;
  std::string which = "all";
  app.add_flag("--json", json, "the GET /v1/defaults document instead of Markdown tables");
  app.add_option("--table", which, "run, presets, analysis or all")
      ->check(CLI::IsMember({"run", "presets", "analysis", "all"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? wetgran::kExitOk : wetgran::kExitUsage;
  }
  if (json) {
    std::cout << wetgran::defaults_document().dump(2) << '\n';
    return wetgran::kExitOk;
  }
  const bool all = which == "all";
  if (all || which == "run") std::cout << wetgran::markdown_table(wetgran::run_parameters());
  if (all) std::cout << '\n';
  if (all || which == "presets") std::cout << wetgran::presets_markdown_table();
  if (all) std::cout << '\n';
  if (all || which == "analysis") std::cout << wetgran::markdown_table(wetgran::analysis_options());
  return wetgran::kExitOk;
}

// The options of a run (wgsim without a subcommand), as given on the command line.
struct RunOptions {
  std::string job_file, out_file, progress_file, checkpoint_file, resume_file, final_checkpoint_file;
  std::string continue_file, parent_job_file;
  double checkpoint_every = 60;
  bool quiet = false, ingest_files = false;
  std::string preset;
  CLI::Option* preset_opt = nullptr;
};

// Every option but the run parameters' (wetgran::cli::ParameterOptions), bound to `o`.
void add_run_options(CLI::App& app, RunOptions& o) {
  o.preset_opt = wetgran::cli::add_preset_option(app, o.preset, "Run parameters");
  app.add_option("--job", o.job_file, "run parameters as JSON (the worker entry point); options override it");
  app.add_option("--out", o.out_file, "write the result JSON here (atomically); default: stdout");
  app.add_option("--progress-file", o.progress_file, "keep a small JSON progress file updated (for Slurm)");
  app.add_flag("-q,--quiet", o.quiet, "no progress bar and no summary");
  app.add_flag("--ingest-files", o.ingest_files,
               "before --out, write the result's stored form next to it (the files the daemon ingests: "
               "result.summary.json, result.stored.gz, frame.stored.gz; wetgran/run/stored_result.h)")
      ->needs("--out");
  auto* checkpoint_opt = app.add_option(
      "--checkpoint", o.checkpoint_file,
      "keep the run's state in this file (replaced atomically at each checkpoint; also written when the run is "
      "stopped by SIGINT or SIGTERM; removed once the result is written)");
  app.add_option("--checkpoint-every", o.checkpoint_every, "CPU seconds of the run between checkpoints")
      ->default_val(o.checkpoint_every)
      ->check(CLI::PositiveNumber)
      ->needs(checkpoint_opt);
  app.add_option("--resume", o.resume_file,
                 "continue the run from this checkpoint file (as --checkpoint writes it); a missing file, or a "
                 "checkpoint that is refused (damaged, of another run or another engine version), is reported on "
                 "stderr and the run starts from step 0");
  app.add_option("--final-checkpoint", o.final_checkpoint_file,
                 "when the run reaches its end, keep its final state in this file (written atomically), for a "
                 "longer run that extends it (--continue-from)");
  auto* parent_opt = app.add_option("--parent-job", o.parent_job_file,
                                    "the parameters (JSON, as --job) of the shorter run this run extends");
  app.add_option("--continue-from", o.continue_file,
                 "continue the trajectory of the --parent-job run from its final checkpoint (--final-checkpoint) "
                 "when there is no checkpoint of this run to resume; a missing or refused one (not the parent's "
                 "final state, or this run does not extend the parent) is reported on stderr and the run starts "
                 "from step 0")
      ->needs(parent_opt);
}

// The run parameters of a job file (as --job and --parent-job take it: the parameters, or a job with "params").
nlohmann::json read_job(const std::string& option, const std::string& file) {
  std::ifstream in(file);
  if (!in) throw wetgran::ValidationError(option, "cannot read " + file, "a readable JSON file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw wetgran::ValidationError(option, std::string("malformed JSON: ") + e.what(), "a JSON object");
  }
  if (j.is_object() && j.contains("params") && j["params"].is_object()) j = j["params"];
  return j;
}

// The run's progress (bar on a terminal, progress file), cancellation by SIGINT and SIGTERM, and its checkpoints
// (kept in `checkpoints` when --checkpoint is given).
wetgran::RunControl run_control(const RunOptions& o, bool bar, std::optional<CheckpointFile>& checkpoints) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  wetgran::RunControl control;
  control.stop = &g_stop;
  control.on_progress = [bar, progress_file = o.progress_file](const wetgran::Progress& p) {
    if (bar) draw_bar(p.fraction, p.wall_seconds);
    if (!progress_file.empty()) {
      nlohmann::json j{{"progress", p.fraction}, {"step", p.step}, {"steps", p.steps_total},
                       {"wall_seconds", p.wall_seconds}};
      try {
        wetgran::support::write_atomically(progress_file, j.dump());
      } catch (const std::exception&) {
        // Progress is advisory; the run goes on.
      }
    }
  };
  if (!o.checkpoint_file.empty()) {
    checkpoints.emplace(o.checkpoint_file);
    control.checkpoint_every_cpu_seconds = o.checkpoint_every;
    control.on_checkpoint = [&checkpoints](std::int64_t step, std::string_view bytes) {
      checkpoints->write(step, bytes);
    };
  }
  if (!o.final_checkpoint_file.empty()) {
    control.on_final_checkpoint = [file = o.final_checkpoint_file](std::string_view bytes) {
      CheckpointFile(file).write(-1, bytes);
    };
  }
  return control;
}

constexpr const char* kParentState = "the final state of the run it extends: ";

// Where the run may start: its own checkpoint (--resume), the final state of the run it extends (--continue-from
// with `continuation`), and what was there but could not be used. What was where a checkpoint should be but could
// not be used is reported on stderr and, for the daemon to show in the run's record, in the result's
// checkpoint_note (docs/result-format.md). No file at all is no note for the run's own checkpoint (its first
// start), but is one for the final state of a run it extends.
struct StartPoints {
  std::optional<std::string> resume_bytes, continue_bytes;
  std::vector<std::string> unused;

  void not_used(const std::string& file, const std::string& what, const std::string& why, bool parent_next) {
    std::fprintf(stderr, "wgsim: %s not used: %s; %s\n", file.c_str(), why.c_str(),
                 parent_next ? "continuing from the parent's final state instead" : "the run starts from step 0");
    unused.push_back(what + why);
  }
};

// The checkpoint files read; continuation->checkpoint is set when the parent's final state is read.
StartPoints read_start_points(const RunOptions& o, const wetgran::RunSpec& rs,
                              std::optional<wetgran::Continuation>& continuation) {
  StartPoints sp;
  const std::uint64_t max_checkpoint_bytes = checkpoint_size_limit(rs);
  if (!o.resume_file.empty()) {
    CheckpointFileRead read = read_checkpoint_file(o.resume_file, max_checkpoint_bytes);
    if (read.absent() && !continuation)
      std::fprintf(stderr, "wgsim: no checkpoint at %s; the run starts from step 0\n", o.resume_file.c_str());
    if (!read.problem.empty()) sp.not_used(o.resume_file, "", read.problem, continuation.has_value());
    sp.resume_bytes = std::move(read.bytes);
  }
  // The run's own checkpoint goes further than its parent's final state: the parent's is read only without it.
  if (continuation && !sp.resume_bytes) {
    CheckpointFileRead read = read_checkpoint_file(o.continue_file, max_checkpoint_bytes);
    if (read.absent()) read.problem = "there is none";
    if (read.bytes) continuation->checkpoint = *(sp.continue_bytes = std::move(read.bytes));
    else sp.not_used(o.continue_file, kParentState, read.problem, false);
  }
  return sp;
}

// The run from its first start point that the engine accepts: each refused start falls back to the next, the
// run's own checkpoint, the parent's final state, step 0.
wetgran::RunResult run_from_start_points(const wetgran::RunSpec& rs, wetgran::RunControl& control,
                                         const RunOptions& o, StartPoints& sp,
                                         const std::optional<wetgran::Continuation>& continuation) {
  struct Start {
    std::string file;
    const std::string* resume;
    const wetgran::Continuation* continuation;
  };
  std::vector<Start> starts;
  if (sp.resume_bytes) starts.push_back({o.resume_file, &*sp.resume_bytes, nullptr});
  if (sp.continue_bytes) starts.push_back({o.continue_file, nullptr, &*continuation});
  starts.push_back({"", nullptr, nullptr});
  for (std::size_t k = 0;; ++k) {
    control.resume_from = starts[k].resume;
    control.continue_from = starts[k].continuation;
    try {
      return wetgran::run_simulation(rs, control);
    } catch (const wetgran::CheckpointError& e) {
      if (k + 1 == starts.size()) throw;
      sp.not_used(starts[k].file, starts[k].continuation ? kParentState : "", e.what(),
                  starts[k + 1].continuation != nullptr);
    }
  }
}

// The result document: the result, its provenance, and the checkpoint_note when a checkpoint was not used.
nlohmann::json result_document(const wetgran::RunResult& res, std::chrono::system_clock::time_point started,
                               const std::vector<std::string>& unused) {
  nlohmann::json doc = wetgran::to_json(res);
  doc["provenance"] = wgsim::provenance(started, std::chrono::system_clock::now());
  doc["provenance"]["continued_from"] =
      res.continued_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(res.continued_from);
  doc["provenance"]["pair_kernel"] = res.pair_kernel;
  if (!unused.empty()) {
    std::string note = "checkpoint not used: ";
    for (std::size_t k = 0; k < unused.size(); ++k) note += (k ? "; " : "") + unused[k];
    note += res.resumed_at_steps.empty() ? "; the run started from step 0"
                                         : "; the run continued from the final state of the run it extends";
    doc["checkpoint_note"] = note;
  }
  return doc;
}

// The result's text to --out (atomically) or stdout; with --ingest-files its stored form first.
void write_result(nlohmann::json doc, const RunOptions& o) {
  std::string text = doc.dump();
  if (o.ingest_files) {
    // Made from the result as its text reads (what a reader of result.json gets), and written before it, so
    // that a result.json is never there without its stored form.
    doc = nlohmann::json();
    const auto stored = wetgran::make_stored_result(nlohmann::json::parse(text));
    wetgran::write_stored_result(std::filesystem::absolute(o.out_file).parent_path(), stored, text.size());
  }
  if (o.out_file.empty()) {
    std::cout << text << '\n';
  } else {
    wetgran::support::write_atomically(o.out_file, text);
  }
}

// The summary of a finished run on stdout: size, steps, mean stress and the protocol's own readings.
void print_summary(const wetgran::RunResult& res, const wetgran::RunSpec& rs) {
  namespace u = wetgran::units;
  const auto& m = res.summary.stress_mean;
  std::printf("N = %d  phi = %.4f  dt = %.4g %s  steps = %lld  cpu = %.2f %s\n", res.N, res.phi_actual, res.dt,
              u::kTimeUnit, static_cast<long long>(res.steps), res.cpu_seconds, u::kCpuTimeUnit);
  std::printf("stress (mean of %zu snapshots, %s): sigma_xx = %.4f  sigma_yy = %.4f  sigma_xy = %.4f\n",
              res.snapshots.size(), u::kStressUnit, m.xx, m.yy, m.xy);
  const auto& sm = res.summary;
  const std::string residual = sm.energy_balance_residual ? std::to_string(*sm.energy_balance_residual) : "n/a";
  if (rs.protocol == wetgran::Protocol::Cosine) {
    std::printf("V mean = %.4g D/%s; nu flow = %s %s; rupture rate = %.4g per %s\n", sm.V_mean, u::kTimeUnit,
                sm.nu_flow ? std::to_string(*sm.nu_flow).c_str() : "n/a", u::kRuptureRateUnit, sm.rupture_rate,
                u::kTimeUnit);
    if (sm.arrest.arrested) {
      std::printf("arrested at t = %.6g %s, F = %.6g F_c", *sm.arrest.time, u::kTimeUnit, *sm.arrest.force);
    } else {
      std::printf("not arrested");
    }
    std::printf("; energy balance residual = %s (fraction of the field's work)\n", residual.c_str());
  } else if (rs.protocol == wetgran::Protocol::Stress) {
    std::printf("shear rate mean = %.4g %s; strain = %.4g; ", sm.shear_rate_mean, u::kShearRateUnit, sm.strain);
    if (sm.startup.happened) std::printf("started at t = %.6g %s; ", *sm.startup.time, u::kTimeUnit);
    if (sm.stress_arrest.happened) {
      std::printf("arrested at t = %.6g %s, stress = %.6g %s", *sm.stress_arrest.time, u::kTimeUnit,
                  *sm.stress_arrest.stress, u::kStressUnit);
    } else {
      std::printf("not arrested");
    }
    std::printf("; energy balance residual = %s (fraction of the boundary work)\n", residual.c_str());
  } else {
    std::printf("nu measured = %.3f %s; energy balance residual = %s (fraction of the shear work)\n",
                sm.nu_measured, u::kRuptureRateUnit, residual.c_str());
  }
}

// The run the parsed options describe, its result written and its summary printed: its exit code. `spec` is
// left holding the parameters as given (for the message of a ValidationError).
int simulate(const RunOptions& o, const wetgran::cli::ParameterOptions& run_options, nlohmann::json& spec) {
  if (!o.job_file.empty()) spec = read_job("--job", o.job_file);
  std::optional<wetgran::Continuation> continuation;
  if (!o.continue_file.empty()) {
    continuation.emplace();
    try {
      continuation->parent = wetgran::run_spec_from_json(read_job("--parent-job", o.parent_job_file));
    } catch (const wetgran::ValidationError& e) {
      throw wetgran::ValidationError("--parent-job", e.what(), "the parameters of the run this run extends");
    }
  }
  spec.update(run_options.given());  // options override the job file
  if (o.preset_opt->count() > 0) spec[wetgran::kPresetParameter] = o.preset;
  const wetgran::RunSpec rs = wetgran::run_spec_from_json(spec);

  const bool bar = !o.quiet && ::isatty(STDERR_FILENO);
  std::optional<CheckpointFile> checkpoints;
  wetgran::RunControl control = run_control(o, bar, checkpoints);
  StartPoints sp = read_start_points(o, rs, continuation);
  const auto started = std::chrono::system_clock::now();
  const wetgran::RunResult res = run_from_start_points(rs, control, o, sp, continuation);
  if (bar) std::fputc('\n', stderr);
  if (!res.resumed_at_steps.empty() && !o.quiet)
    std::fprintf(stderr, "wgsim: continued from the checkpoint at step %lld\n",
                 static_cast<long long>(res.resumed_at_steps.back()));
  write_result(result_document(res, started, sp.unused), o);
  // A cancelled run keeps its checkpoint to be resumed; a finished one's result says everything.
  if (checkpoints && res.status != wetgran::RunStatus::Cancelled) checkpoints->remove();
  if (res.status != wetgran::RunStatus::Ok) {
    std::fprintf(stderr, "wgsim: run %s: %s\n", wetgran::to_string(res.status), res.error.c_str());
    return res.status == wetgran::RunStatus::Cancelled ? wetgran::kExitCancelled : wetgran::kExitFailed;
  }
  if (!o.quiet && !o.out_file.empty()) print_summary(res, rs);
  return wetgran::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "fit") return wgsim_fit_main(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "parameters") return wgsim_parameters_main(argc - 1, argv + 1);

  CLI::App app{"wgsim: one wet-granular shear run (wetgran engine " + std::string(wetgran::kEngineVersion) + ")"};
  app.footer("Subcommands: wgsim fit RESULT.json... fits the arrest stress (wgsim fit --help); wgsim parameters\n"
             "prints every run parameter, protocol preset and analysis option with its default, range and unit.");
  // A repeated option overrides the earlier one, as in most command lines (scripts append to a base).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // One option per run parameter (the table in parameters/run_parameters.cpp); the values are collected into
  // JSON and read by the same code as the daemon's requests, so errors read the same everywhere.
  const wetgran::cli::ParameterOptions run_options(app, wetgran::run_parameters(), "Run parameters");
  RunOptions options;
  add_run_options(app, options);
  app.allow_extras();  // unknown arguments are kept, to be reported before what CLI11 would say
  const auto unknown = [&]() -> bool {
    const auto message = wetgran::cli::unknown_argument(app, "wgsim", {"fit", "parameters"});
    if (message) std::fprintf(stderr, "wgsim: %s\n", message->c_str());
    return message.has_value();
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0 && unknown()) return wetgran::kExitUsage;
    return app.exit(e) == 0 ? wetgran::kExitOk : wetgran::kExitUsage;
  }
  if (unknown()) return wetgran::kExitUsage;

  nlohmann::json spec = nlohmann::json::object();
  try {
    return simulate(options, run_options, spec);
  } catch (const wetgran::ValidationError& e) {
    const std::string option = wetgran::cli::option_for_field(wetgran::run_parameters(), e.field());
    // A value the user did not give is the parameter's default or its preset's: say so, or the error reads as
    // a mystery.
    // A value given on the command line but refused by its own range check never reached `spec`: no note then.
    const CLI::Option* given = option.empty() ? nullptr : app.get_option_no_throw(option);
    const bool on_command_line = given != nullptr && given->count() > 0;
    const std::string note =
        option.empty() || on_command_line ? "" : wetgran::cli::untyped_value_note(spec, e.field());
    std::fprintf(stderr, "wgsim: %s%s%s\n", e.what(), option.empty() ? "" : ("; option " + option).c_str(),
                 note.empty() ? "" : (" (" + note + ")").c_str());
    return wetgran::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wgsim: %s\n", e.what());
    return wetgran::kExitFailed;
  }
}
