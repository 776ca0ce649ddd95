// Analysis layer: uniform-shear filter, per-run digests, arrest-stress fits, theory, shear-band
// probabilities, error against CPU time (docs/analysis.md). Works on the result JSON that wgsim writes
// (common/src/run/run_result.cpp), so the same code serves `wgsim fit` and the daemon's /v1/fits,
// /v1/shear-bands. Every output field is described in docs/analysis.md.
//
// Two stages, so the daemon never re-parses full results on a query:
//   1. digest_run(result JSON, options) -> RunDigest: a few numbers per run (accepted-snapshot means, counts).
//   2. fit_point / shear_bands on many digests -> Fit / ShearBands, written once by to_json.
//
// One concept per header:
//   analysis/filter.h           uniform-shear filter (FilterMode, FilterOptions, accept_profile)
//   analysis/digest.h           RunDigest, digest_run, to_json, digest_from_json
//   analysis/aggregate.h        per-shear-rate means and standard errors across runs, grouping
//   analysis/flow_curve_fit.h   weighted a + b gd^2, Herschel-Bulkley (Levenberg-Marquardt)
//   analysis/bootstrap.h        bootstrap over runs for sigma_a
//   analysis/theory.h           nu(phi, eps), predicted sigma_a, ratios
//   analysis/error_vs_cpu.h     sigma_a's error against CPU seconds, projected cost
//   analysis/fit.h              Fit: the Fit document as a value, to_json, fit_from_json
//   analysis/arrest_fit.h       FitOptions, fit_point: computes a Fit
//   analysis/shear_band_result.h ShearBands: the shear-band document as a value, to_json, from_json
//   analysis/shear_bands.h      shear_bands: computes ShearBands
//   analysis/answers.h          the daemon's answers around them (GET /v1/fits, /v1/shear-bands)
//   analysis/cosine_digest.h    CosineDigest: one cosine run reduced, to_json, cosine_digest_from_json
//   analysis/critical_force.h   CriticalForce: F_c, nu_cosine, nu_shear of one point; critical_force
//   analysis/universality.h     Universality: B fitted over the critical forces; universality
//   analysis/stress_flow_curve.h StressFlowCurve: the stress protocol's flow curve and thresholds
#pragma once

#include <nlohmann/json.hpp>  // callers get the full json type with the documents they receive

#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/answers.h"
#include "wetgran/analysis/arrest_fit.h"
#include "wetgran/analysis/bootstrap.h"
#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/analysis/critical_force.h"
#include "wetgran/analysis/digest.h"
#include "wetgran/analysis/error_vs_cpu.h"
#include "wetgran/analysis/fit.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/flow_curve_fit.h"
#include "wetgran/analysis/shear_band_result.h"
#include "wetgran/analysis/shear_bands.h"
#include "wetgran/analysis/theory.h"
#include "wetgran/analysis/stress_flow_curve.h"
#include "wetgran/analysis/universality.h"
