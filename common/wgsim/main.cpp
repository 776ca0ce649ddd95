// wgsim: one run without a server. `wgsim [options] --out result.json`, `wgsim --job job.json --out
// result.json` (the worker entry point, also under Slurm), `wgsim fit FILE...` (analysis, fit_command.cpp).
// Exit codes: 0 ok, 1 the run failed (the result file says why), 2 bad usage or parameter, 3 cancelled.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fit_command.h"
#include "wetgran/cli/unknown_arguments.h"
#include "wetgran/engine.h"
#include "wetgran/units.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Writes next to the target and renames, so a reader never sees a half-written file.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

void draw_bar(double fraction, double wall) {
  const int width = 40, filled = static_cast<int>(fraction * width);
  const double eta = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %6.1fs  ETA %6.1fs", filled, "########################################",
               width - filled, "", 100 * fraction, wall, eta);
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "fit") return wgsim_fit_main(argc - 1, argv + 1);

  CLI::App app{"wgsim: one wet-granular shear run (wetgran engine " + std::string(wetgran::kEngineVersion) + ")"};
  app.footer("Subcommand: wgsim fit RESULT.json... fits the arrest stress (wgsim fit --help).");
  // A repeated option overrides the earlier one, as in most command lines (scripts append to a base).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Options mirror RunSpec's JSON fields (with - for _); they are collected into JSON and validated
  // by the same code as the daemon's requests, so errors read the same everywhere.
  nlohmann::json spec = nlohmann::json::object();
  std::string job_file, out_file, progress_file, dt_text;
  bool no_profiles = false, no_window = false, no_frame = false, quiet = false;
  struct NumOpt {
    const char* flag;
    const char* field;
    double value;
    const char* help;
  };
  std::vector<NumOpt> nums = {
      {"--phi", "phi", 0, "packing fraction"},
      {"--eps", "eps", 0, "capillary energy eps = F_c s_c (0: dry)"},
      {"--shear-rate", "shear_rate", 0, "shear rate (1/tau)"},
      {"--L", "L", 0, "box side (D)"},
      {"--strain", "strain", 0, "total strain (default 10)"},
      {"--strain-skip", "strain_skip", 0, "strain where measurement starts (default 4)"},
      {"--C", "C", 0, "hardness C (default 1e4)"},
      {"--alpha", "alpha", 0, "repulsion exponent (default 1.5)"},
      {"--dt-factor", "dt_factor", 0, "multiplier of the automatic dt"},
      {"--skin", "skin", 0, "neighbour-list skin (D)"},
      {"--velocity-noise", "velocity_noise", 0, "initial velocity noise (D/tau)"},
      {"--max-overlap", "max_overlap", 0, "stability guard: max overlap / R_s"},
      {"--energy-tol", "energy_tol", 0, "stability guard: max relative energy-ledger error"},
  };
  for (auto& o : nums) app.add_option(o.flag, o.value, o.help);
  std::int64_t seed = 0, snapshots = 0;
  app.add_option("--seed", seed, "random seed (default 1)");
  app.add_option("--snapshots", snapshots, "snapshots from --strain-skip to --strain (default 150)");
  app.add_option("--dt", dt_text, "time step: auto or a number (tau)");
  std::string integrator;
  app.add_option("--integrator", integrator, "gear5 (default) or verlet");
  app.add_flag("--no-profiles", no_profiles, "do not compute the 10-stripe profiles");
  app.add_flag("--no-window", no_window, "do not compute window averages");
  app.add_flag("--no-frame", no_frame, "do not keep the final configuration");
  app.add_option("--job", job_file, "run parameters as JSON (the worker entry point); options override it");
  app.add_option("--out", out_file, "write the result JSON here (atomically); default: stdout");
  app.add_option("--progress-file", progress_file, "keep a small JSON progress file updated (for Slurm)");
  app.add_flag("-q,--quiet", quiet, "no progress bar and no summary");
  app.allow_extras();  // unknown arguments are kept, to be reported before what CLI11 would say
  const auto unknown = [&]() -> bool {
    const auto message = wetgran::cli::unknown_argument(app, "wgsim", {"fit"});
    if (message) std::fprintf(stderr, "wgsim: %s\n", message->c_str());
    return message.has_value();
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0 && unknown()) return 2;
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (unknown()) return 2;

  try {
    if (!job_file.empty()) {
      std::ifstream in(job_file);
      if (!in) throw wetgran::ValidationError("--job", "cannot read " + job_file, "a readable JSON file");
      try {
        spec = nlohmann::json::parse(in);
      } catch (const nlohmann::json::parse_error& e) {
        throw wetgran::ValidationError("--job", std::string("malformed JSON: ") + e.what(), "a JSON object");
      }
      if (spec.is_object() && spec.contains("params") && spec["params"].is_object()) spec = spec["params"];
    }
    for (const auto& o : nums)
      if (app.count(o.flag)) spec[o.field] = o.value;
    if (app.count("--seed")) {
      if (seed < 0) throw wetgran::ValidationError("seed", "must be a non-negative integer", "integer [0, 2^53]");
      spec["seed"] = seed;
    }
    if (app.count("--snapshots")) spec["snapshots"] = snapshots;
    if (app.count("--dt")) {
      if (dt_text == "auto") {
        spec["dt"] = "auto";
      } else {
        try {
          std::size_t used = 0;
          spec["dt"] = std::stod(dt_text, &used);
          if (used != dt_text.size()) throw std::invalid_argument("trailing");
        } catch (const std::exception&) {
          throw wetgran::ValidationError("dt", "'" + dt_text + "' is not a number", "\"auto\" or (0, 1]");
        }
      }
    }
    if (app.count("--integrator")) spec["integrator"] = integrator;
    if (no_profiles) spec["profiles"] = false;
    if (no_window) spec["window"] = false;
    if (no_frame) spec["frame"] = false;
    const wetgran::RunSpec rs = wetgran::run_spec_from_json(spec);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const bool bar = !quiet && ::isatty(STDERR_FILENO);
    wetgran::RunControl control;
    control.stop = &g_stop;
    control.on_progress = [&](const wetgran::Progress& p) {
      if (bar) draw_bar(p.fraction, p.wall_seconds);
      if (!progress_file.empty()) {
        nlohmann::json j{{"progress", p.fraction}, {"step", p.step}, {"steps", p.steps_total},
                         {"wall_seconds", p.wall_seconds}};
        try {
          write_atomically(progress_file, j.dump());
        } catch (const std::exception&) {
          // Progress is advisory; the run goes on.
        }
      }
    };
    const wetgran::RunResult res = wetgran::run_simulation(rs, control);
    if (bar) std::fputc('\n', stderr);
    const std::string text = wetgran::to_json(res).dump();
    if (out_file.empty()) {
      std::cout << text << '\n';
    } else {
      write_atomically(out_file, text);
    }
    if (res.status != wetgran::RunStatus::Ok) {
      std::fprintf(stderr, "wgsim: run %s: %s\n", wetgran::to_string(res.status), res.error.c_str());
      return res.status == wetgran::RunStatus::Cancelled ? 3 : 1;
    }
    if (!quiet && !out_file.empty()) {
      namespace u = wetgran::units;
      const auto& m = res.summary.stress_mean;
      std::printf("N = %d  phi = %.4f  dt = %.4g %s  steps = %lld  cpu = %.2f %s\n", res.N, res.phi_actual, res.dt,
                  u::kTimeUnit, static_cast<long long>(res.steps), res.cpu_seconds, u::kCpuTimeUnit);
      std::printf("stress (mean of %zu snapshots, %s): sigma_xx = %.4f  sigma_yy = %.4f  sigma_xy = %.4f\n",
                  res.snapshots.size(), u::kStressUnit, m.xx, m.yy, m.xy);
      std::printf("nu measured = %.3f %s; energy balance residual = %s (fraction of the shear work)\n",
                  res.summary.nu_measured, u::kRuptureRateUnit,
                  res.summary.energy_balance_residual ? std::to_string(*res.summary.energy_balance_residual).c_str()
                                                      : "n/a");
    }
    return 0;
  } catch (const wetgran::ValidationError& e) {
    std::fprintf(stderr, "wgsim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wgsim: %s\n", e.what());
    return 1;
  }
}
