// The arrest-stress fit (analysis::Fit, docs/analysis.md) as a human-readable report: the one printer
// of `wgsim fit --table` and `wgclient fit`, with the units of units.h. It prints a FitAnswer (the fit
// or the reason there is none); what only the daemon knows (`missing`, `runs_done`) is shown when set.
#pragma once

#include <map>
#include <ostream>
#include <string>

#include "wetgran/analysis/answers.h"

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
// An answer without a fit prints the reason (and the hint) instead.
void print_fit_table(std::ostream& out, const analysis::FitAnswer& answer, const FitReportExtras& extras = {});

// Several points (GET /v1/fits without phi): one line per phi; `extras` by phi.
void print_fit_summary(std::ostream& out, const analysis::FitAnswers& fits,
                       const std::map<double, FitReportExtras>& extras = {});

}  // namespace wetgran::report
