#include "fit_command.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "critical_command.h"
#include "stress_command.h"
#include "result_file.h"

#include "wetgran/analysis.h"
#include "wetgran/analysis/analysis_request.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/cli/unknown_arguments.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/exit_codes.h"
#include "wetgran/report/fit_report.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/provenance.h"

namespace {

namespace wa = wetgran::analysis;
using nlohmann::json;

// The hint when a shear rate has too few runs for its standard error.
constexpr char kSparseRatesHint[] = "(--skip-sparse leaves such shear rates out of the fit)";

struct FitArgs {
  std::vector<std::string> files;
  bool table = false, bands = false, critical = false, universality = false, stress = false;
};

// A cosine result given to the shear fit: the files are fine, the command is not.
class CosineResultGiven : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and digests one shear result file; throws std::runtime_error naming the file (CosineResultGiven
// for a cosine run).
wa::RunDigest digest_file(const std::string& path, const wa::FilterOptions& filter) {
  const json result = read_result_file(path);
  if (wa::is_cosine_result(result))
    throw CosineResultGiven(path +
                            ": a cosine run (params.protocol \"cosine\"): cosine runs are analysed by the "
                            "critical-force analysis (use wgsim fit --critical or --universality)");
  try {
    return wa::digest_run(result, filter, path);
  } catch (const wetgran::ValidationError& e) {
    throw std::runtime_error(path + ": not a wgsim result: " + e.what());
  }
}

// The fit of each point of the shear runs on stdout (one document, or an array of them), a point without a fit
// as a document saying why; with `table` each point's fit report on stderr. kExitFailed when a point has no fit.
int print_shear_fits(const std::vector<wa::RunDigest>& digests, const wa::FitOptions& opt, bool table) {
  int rc = wetgran::kExitOk;
  json docs = json::array();
  std::vector<wa::FitAnswer> answers;  // for the report
  std::vector<std::string> hints;      // per point: how to get a fit where there is none
  for (const auto& group : wa::group_by_point(digests)) {
    wa::FitAnswer& a = answers.emplace_back();
    a.phi = group.key.phi;
    a.eps = group.key.eps;
    a.L = group.key.L;
    a.filter = opt.filter;
    try {
      a.fit = wa::fit_point(group.runs, opt);
      docs.push_back(to_json(*a.fit));
      hints.emplace_back();
    } catch (const std::invalid_argument& e) {
      // The other points still get their fit; this one says why it has none.
      a.error = e.what();
      const auto* insufficient = dynamic_cast<const wa::InsufficientDataError*>(&e);
      hints.push_back(insufficient && insufficient->sparse_rates() ? kSparseRatesHint : "");
      docs.push_back({{"schema_version", wa::kFitSchemaVersion},
                      {"kind", wa::kFitKind},
                      {"phi", group.key.phi},
                      {"eps", group.key.eps},
                      {"L", group.key.L},
                      {"error", a.error}});
      // Without --table this line is the report of the failure; with it, the table says it.
      if (!table)
        std::cerr << "wgsim fit: phi = " << group.key.phi << ", eps = " << group.key.eps << ", L = " << group.key.L
                  << ": " << e.what() << (hints.back().empty() ? "" : " " + hints.back()) << "\n";
      rc = wetgran::kExitFailed;
    }
  }
  const nlohmann::json provenance = wetgran::computed_provenance(std::chrono::system_clock::now());
  for (auto& d : docs) d["provenance"] = provenance;
  std::cout << (docs.size() == 1 ? docs[0] : docs).dump(2) << "\n";
  if (table)
    for (std::size_t i = 0; i < answers.size(); ++i) {
      wetgran::report::FitReportExtras extras;
      extras.no_fit_hint = hints[i];
      if (i > 0) std::cerr << "\n";
      wetgran::report::print_fit_table(std::cerr, answers[i], extras);
    }
  return rc;
}

// The flags that choose what is printed: the report, the band probabilities, or the cosine and stress analyses.
void add_output_flags(CLI::App& app, FitArgs& args) {
  app.add_flag("--table", args.table, "also print the fit report (wgclient fit's table) on stderr");
  app.add_flag("--bands", args.bands,
               "print only the shear-band probability (rejected fraction) per point and shear rate, no fit");
  auto* critical = app.add_flag(
      "--critical", args.critical,
      "print the critical forces of the cosine runs per (phi, eps, L) ({points: [...]}); the shear runs among the "
      "files give nu_shear");
  app.add_flag("--universality", args.universality,
               "print the fit of B in nu_cosine = B g(phi, eps) over the critical forces of the cosine runs")
      ->excludes(critical);
  app.add_flag("--stress", args.stress,
               "print the flow curve of the stress runs per (phi, eps, L) ({points: [...]}): the steady shear rate per "
               "imposed stress, the arrested runs, sigma_y and sigma_a_stress bracketed; the shear runs among the files "
               "give the rate-controlled fit beside it; --table prints its table on stderr")
      ->excludes(critical);
}

int usage_error(const std::string& message) {
  std::cerr << "wgsim fit: " << message << "\n";
  return wetgran::kExitUsage;
}

// The shear fit (or with --bands the band probabilities) of the files, all shear results.
int shear_fit(const FitArgs& args, const wa::FitOptions& opt) {
  std::vector<wa::RunDigest> digests;
  try {
    for (const auto& f : args.files) digests.push_back(digest_file(f, opt.filter));
  } catch (const CosineResultGiven& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    std::cerr << "wgsim fit: " << e.what() << "\n";
    return wetgran::kExitFailed;
  }

  if (args.bands) {  // the same document as GET /v1/shear-bands
    std::cout << to_json(wa::shear_bands(digests, opt.filter, opt.mix_options)).dump(2) << "\n";
    return wetgran::kExitOk;
  }

  return print_shear_fits(digests, opt, args.table);
}

}  // namespace

int wgsim_fit_main(int argc, char** argv) {
  FitArgs args;
  CLI::App app{"wgsim fit: arrest-stress fit of wgsim result files, or with --critical / --universality the "
               "critical-force analysis of cosine runs (docs/analysis.md)",
               "wgsim fit"};
  app.add_option("files", args.files, "result JSON files written by wgsim")->required()->check(CLI::ExistingFile);
  const wetgran::cli::ParameterOptions analysis(app, wetgran::analysis_options(), "Analysis options");
  add_output_flags(app, args);
  app.allow_extras();  // unknown arguments are kept, to be reported before what CLI11 would say
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    if (auto unknown = wetgran::cli::unknown_argument(app, "wgsim fit")) return usage_error(*unknown);
    return usage_error(std::string(e.what()) + " (see wgsim fit --help)");
  }
  if (auto unknown = wetgran::cli::unknown_argument(app, "wgsim fit")) return usage_error(*unknown);

  wa::FitOptions opt;
  try {
    opt = wa::fit_options_from(analysis.given());
  } catch (const wetgran::ValidationError& e) {
    return usage_error(std::string(e.what()) + "; option " +
                       wetgran::cli::option_for_field(wetgran::analysis_options(), e.field()));
  }

  if (args.stress) {
    if (args.bands || args.universality) return usage_error("--bands and --universality are not for --stress");
    return wgsim_fit_stress(args.files, opt, args.table);
  }
  if (args.critical || args.universality) {
    if (args.table || args.bands) return usage_error("--table and --bands are for shear fits, not with --critical or "
                                                     "--universality");
    return wgsim_fit_cosine(args.files, opt, args.critical ? CosineOutput::CriticalForces : CosineOutput::Universality);
  }
  return shear_fit(args, opt);
}
