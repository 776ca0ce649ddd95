// `wgsim fit --critical FILE...` and `wgsim fit --universality FILE...`: the critical-force analysis of
// cosine results, offline (docs/analysis.md, Critical force and universality). The shear results among the
// files are fitted per point as plain `wgsim fit` does, and their theory.nu_measured is the point's nu_shear.
// --critical prints {points: [critical-force documents]} (the GET /v1/critical-forces document), one per
// (phi, eps, L) with cosine runs; --universality prints the universality document over all of them (L null).
// Exit codes: 0 ok; 1 a file could not be read, no cosine result was given, a point has no F_c (--critical)
// or B could not be fitted (--universality).
#pragma once

#include <string>
#include <vector>

#include "wetgran/analysis/arrest_fit.h"

enum class CosineOutput { CriticalForces, Universality };

int wgsim_fit_cosine(const std::vector<std::string>& files, const wetgran::analysis::FitOptions& opt,
                     CosineOutput output);
