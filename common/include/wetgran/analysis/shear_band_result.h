// ShearBands: the shear-band probabilities of any mix of (phi, eps, L) points as a value, the document of
// shear_bands (shear_bands.h; GET /v1/shear-bands, wgsim fit --bands), described in docs/analysis.md.
// to_json writes the document and shear_bands_from_json reads it back. A probability is a fraction of
// snapshots; an undefined number (an error from fewer than 2 runs) is NaN here and null in the JSON.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis {

inline constexpr int kShearBandsSchemaVersion = 1;
inline constexpr char kShearBandsKind[] = "shear_band_probability";

// One shear rate of one point (points[].by_shear_rate[]).
struct ShearBandRate {
  double shear_rate = 0;  // 1/tau
  double probability = 0, probability_err = 0;
  int runs = 0, runs_failed = 0, runs_without_accepted = 0;
  long accepted = 0, rejected = 0;
};

// One (phi, eps, L) (points[]): over its ok runs at shear rates > 0.
struct ShearBandPoint {
  double phi = 0, eps = 0, L = 0;
  double probability = 0, probability_err = 0;
  double pooled_fraction = 0;  // all rejected / all snapshots
  int runs = 0, runs_failed = 0;
  long accepted = 0, rejected = 0;
  std::vector<ShearBandRate> by_shear_rate;
  std::vector<std::string> warnings;  // e.g. unevenly sampled shear rates
  OptionChoice options;               // the set of protocol options taken (option_sets.h)
};

struct ShearBands {
  FilterOptions filter;
  std::string method =
      "rejected fraction of snapshots: per shear rate the mean over runs of each run's fraction with its "
      "standard error across runs; per point the equal-weight mean over the shear rates, error "
      "sqrt(sum of the rates' squared errors) / number of rates";
  std::vector<ShearBandPoint> points;  // sorted by L, eps, phi
};

// The document's tables (wetgran/support/document.h).
const document::Table<ShearBandRate>& document_table(document::Tag<ShearBandRate>);
const document::Table<ShearBandPoint>& document_table(document::Tag<ShearBandPoint>);
const document::Table<ShearBands>& document_table(document::Tag<ShearBands>);

nlohmann::json to_json(const ShearBands& bands);
// Members it does not know (the daemon's runs_done, missing, ...) are ignored. Throws
// wetgran::ValidationError naming the JSON path of a missing or malformed field.
ShearBands shear_bands_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
