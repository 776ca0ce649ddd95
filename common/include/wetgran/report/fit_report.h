// The arrest-stress fit (the Fit document, docs/analysis.md) as a human-readable report: the one printer
// of `wgsim fit --table` and `wgclient fit`. It reads the document's keys and prints what is there, with
// the units of units.h; the keys only the daemon adds (`missing`, `runs_done`) are shown when present.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace wetgran::report {

// What the caller knows about a point beyond its Fit document: runs that ended failed or cancelled
// without a result the fit could read (the daemon keeps no result of those), and a hint on how to get
// a fit when there is none, in the flag names of the program that prints it.
struct FitReportExtras {
  int failed = 0, cancelled = 0;
  std::string no_fit_hint;
};

// One point's fit: the counts of runs and snapshots, the components a + b gd^2 with uncertainties (next
// to the paper's where it has them), sigma_a, bootstrap, Herschel-Bulkley, theory and ratios, the
// points, the shear-band probability, the error-vs-CPU-time projection, warnings. A document with
// "error" prints the reason (and the hint) instead.
void print_fit_table(std::ostream& out, const nlohmann::json& fit, const FitReportExtras& extras = {});

// Several points ({"eps", "L", "fits": [...]}): one line per phi; `extras` by phi.
void print_fit_summary(std::ostream& out, const nlohmann::json& fits,
                       const std::map<double, FitReportExtras>& extras = {});

// The member `key` of a fit document's object, or null when `j` is not an object or has no such member.
const nlohmann::json& member(const nlohmann::json& j, const char* key);

}  // namespace wetgran::report
