// `wgsim fit --stress FILE...`: the flow curve of stress-protocol results, offline (docs/analysis.md, Stress
// runs; analysis/stress_flow_curve.h). The shear results among the files are fitted per point as plain
// `wgsim fit` does, and the point's fit document is the curve's shear_fit. Prints {points: [...]}, one per
// (phi, eps, L) with stress runs; with --table also the text table on stderr.
// Exit codes: 0 ok; 1 a file could not be read or no stress result was given.
#pragma once

#include <string>
#include <vector>

#include "wetgran/analysis/arrest_fit.h"

int wgsim_fit_stress(const std::vector<std::string>& files, const wetgran::analysis::FitOptions& opt, bool table);
