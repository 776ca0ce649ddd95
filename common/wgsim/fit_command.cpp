#include "fit_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wetgran/analysis.h"
#include "wetgran/run_spec.h"

namespace {

namespace wa = wetgran::analysis;
using nlohmann::json;

struct FitArgs {
  std::vector<std::string> files;
  std::string filter = "amplitude";  // the calibrated default (FilterOptions)
  double threshold = 0.3;
  bool window = false, table = false, skip_sparse = false, bands = false;
  int bootstrap = 200;
};

// Reads and digests one result file; throws std::runtime_error naming the file.
wa::RunDigest digest_file(const std::string& path, const wa::FilterOptions& filter) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  json result;
  try {
    result = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  try {
    return wa::digest_run(result, filter, path);
  } catch (const wetgran::ValidationError& e) {
    throw std::runtime_error(path + ": not a wgsim result: " + e.what());
  }
}

std::string number(const json& v, const char* format = "%.4g") {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

// The short human summary of one Fit document.
void print_table(std::ostream& out, const json& doc) {
  out << "phi = " << doc["phi"] << ", eps = " << doc["eps"] << ", L = " << doc["L"] << "  (filter "
      << doc["filter"]["mode"].get<std::string>() << " " << doc["filter"]["threshold"] << ", "
      << doc["filter"]["profiles"].get<std::string>() << " profiles; " << doc["runs"]["used"] << " runs used, "
      << doc["runs"]["without_accepted"] << " without accepted snapshots, " << doc["runs"]["failed"] << " failed)\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-4s %10s %10s %10s %10s %9s   %s\n", "", "a", "a_err", "b", "b_err", "chi2/dof",
                "HB n (flags)");
  out << line;
  for (const char* c : {"xx", "xy", "yx", "yy"}) {
    const json& f = doc["components"][c];
    const json& hb = f["herschel_bulkley"];
    std::string flags = hb.contains("flags") && !hb["flags"].empty() ? " " + hb["flags"].dump() : "";
    std::snprintf(line, sizeof line, "  %-4s %10s %10s %10s %10s %9s   %s%s\n", c, number(f["a"]).c_str(),
                  number(f["a_err"]).c_str(), number(f["b"]).c_str(), number(f["b_err"]).c_str(),
                  number(f["chi2_dof"], "%.3g").c_str(), number(hb.value("n", json())).c_str(), flags.c_str());
    out << line;
  }
  out << "  sigma_a = " << number(doc["sigma_a"]) << " +- " << number(doc["sigma_a_err"]) << " F_c/D";
  if (doc["sigma_a_bootstrap"].is_object())
    out << "  (bootstrap 68 %: " << number(doc["sigma_a_bootstrap"]["ci68"][0]) << " .. "
        << number(doc["sigma_a_bootstrap"]["ci68"][1]) << ")";
  out << "\n";
  const json& t = doc["theory"];
  if (t["defined"].get<bool>())
    out << "  theory: nu = " << number(t["nu"]) << " (measured " << number(t["nu_measured"])
        << "), n_a nu eps = " << number(t["sigma_a_pred"]) << ", sigma_a/(n_a nu eps) = " << number(t["ratio_na"])
        << " +- " << number(t["ratio_na_err"]) << " (stat) +- " << number(t["ratio_na_err_sys"]) << " (B)\n";
  else
    out << "  theory: " << t["reason"].get<std::string>() << "\n";
  const json& e = doc["error_vs_cpu"];
  out << "  shear-band probability " << number(doc["shear_band_probability"]) << " +- "
      << number(doc["shear_band_probability_err"]) << "; CPU spent " << number(e["cpu_seconds_spent"])
      << " s, projected for 5 % " << number(e["cpu_seconds_to_5pct"]) << " s, for 1 % "
      << number(e["cpu_seconds_to_1pct"]) << " s\n";
  for (const auto& w : doc["warnings"]) out << "  warning: " << w.get<std::string>() << "\n";
}

}  // namespace

int wgsim_fit_main(int argc, char** argv) {
  FitArgs args;
  CLI::App app{"wgsim fit: arrest-stress fit of wgsim result files (docs/analysis.md)", "wgsim fit"};
  app.add_option("files", args.files, "result JSON files written by wgsim")->required()->check(CLI::ExistingFile);
  app.add_option("--filter", args.filter,
                 "uniform-shear filter: amplitude (default; |u-w| > t gd L/2 rejects) or local (> t|w|)")
      ->check(CLI::IsMember({"local", "amplitude"}));
  app.add_option("--threshold", args.threshold, "allowed relative deviation t (default 0.3)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--window", args.window, "filter and average the window-averaged profiles and stresses");
  app.add_flag("--table", args.table, "also print a short human table (on stderr)");
  app.add_option("--bootstrap", args.bootstrap, "bootstrap replicas over runs (0: off; default 200)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--bands", args.bands,
               "print only the shear-band probability (rejected fraction) per point and shear rate, no fit");
  app.add_flag("--skip-sparse", args.skip_sparse,
               "leave out shear rates with fewer than 2 usable runs instead of failing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "wgsim fit: " << e.what() << " (see wgsim fit --help)\n";
    return 2;
  }

  wa::FitOptions opt;
  opt.filter.mode = wa::filter_mode_from_string(args.filter);
  opt.filter.threshold = args.threshold;
  opt.filter.use_window = args.window;
  opt.bootstrap_replicas = args.bootstrap;
  opt.skip_sparse_rates = args.skip_sparse;

  std::vector<wa::RunDigest> digests;
  try {
    for (const auto& f : args.files) digests.push_back(digest_file(f, opt.filter));
  } catch (const std::exception& e) {
    std::cerr << "wgsim fit: " << e.what() << "\n";
    return 1;
  }

  if (args.bands) {  // the same document as GET /v1/shear-bands
    std::cout << wa::shear_bands(digests, opt.filter).dump(2) << "\n";
    return 0;
  }

  int rc = 0;
  json docs = json::array();
  for (const auto& group : wa::group_by_point(digests)) {
    try {
      docs.push_back(wa::fit_point(group.runs, opt));
    } catch (const std::invalid_argument& e) {
      // The other points still get their fit; this one says why it has none.
      std::cerr << "wgsim fit: phi = " << group.key.phi << ", eps = " << group.key.eps << ", L = " << group.key.L
                << ": " << e.what() << "\n";
      docs.push_back({{"schema_version", wa::kFitSchemaVersion},
                      {"kind", "arrest_stress_fit"},
                      {"phi", group.key.phi},
                      {"eps", group.key.eps},
                      {"L", group.key.L},
                      {"error", e.what()}});
      rc = 1;
    }
  }
  std::cout << (docs.size() == 1 ? docs[0] : docs).dump(2) << "\n";
  if (args.table)
    for (const auto& d : docs) {
      if (d.contains("error"))
        std::cerr << "phi = " << d["phi"] << ", eps = " << d["eps"] << ", L = " << d["L"] << ": "
                  << d["error"].get<std::string>() << "\n";
      else
        print_table(std::cerr, d);
    }
  return rc;
}
