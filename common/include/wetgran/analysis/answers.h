// The daemon's analysis answers around the documents (GET /v1/fits, GET /v1/shear-bands; docs/api.md):
// a point's Fit, or the reason there is none, with the runs done and the runs still to come. The server
// writes them with to_json and wgclient reads them with the *_from_json functions, both from the answers' field
// tables, so both sides agree on one set of fields. The filter is echoed as the query gave it: {mode,
// threshold, window}.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/fit.h"
#include "wetgran/analysis/shear_band_result.h"
#include "wetgran/support/document.h"

namespace wetgran::analysis {

// Runs of a point not done yet ("missing"): {queued, running, total, per_shear_rate: [{shear_rate,
// queued, running}]}.
struct PendingRuns {
  struct AtRate {
    double shear_rate = 0;
    int queued = 0, running = 0;
  };
  int queued = 0, running = 0, total = 0;
  std::vector<AtRate> per_shear_rate;
};

// Its tables (wetgran/support/document.h).
const document::Table<PendingRuns::AtRate>& document_table(document::Tag<PendingRuns::AtRate>);
const document::Table<PendingRuns>& document_table(document::Tag<PendingRuns>);

nlohmann::json to_json(const PendingRuns& p);
PendingRuns pending_runs_from_json(const nlohmann::json& j, const std::string& path);

// {mode, threshold, window}: the filter as the answers echo the query (FilterEcho's table).
nlohmann::json filter_echo_json(const FilterOptions& f);

// One point of GET /v1/fits. With a fit, the Fit document with the point and the filter as the query gave them,
// runs_done, missing and complete; without, {phi, eps, L, filter, error, sigma_a: null, sigma_a_err: null,
// components: null, runs_done, ...}.
struct FitAnswer {
  double phi = 0, eps = 0, L = 0;
  FilterOptions filter;
  std::optional<Fit> fit;
  std::string error;                   // why there is no fit
  std::optional<int> runs_done;        // done runs at the point
  std::optional<PendingRuns> missing;  // runs still to come ("complete" is missing.total == 0)
  std::optional<nlohmann::json> provenance;  // the daemon's: when its cached answer was made
};

// GET /v1/fits without phi: {eps, L, filter, fits: [FitAnswer...]}.
struct FitAnswers {
  double eps = 0, L = 0;
  FilterOptions filter;
  std::vector<FitAnswer> fits;
};

// GET /v1/shear-bands: the ShearBands document (or the reason there is none, or no points when no run is
// done) with eps, L, filter, runs_done, missing: [{phi, queued, running, total, per_shear_rate}] and complete.
struct ShearBandsAnswer {
  double eps = 0, L = 0;
  FilterOptions filter;
  std::optional<ShearBands> bands;   // none: no run done yet, or `error`
  std::optional<std::string> error;  // why the probabilities could not be computed
  std::optional<int> runs_done;
  std::optional<std::vector<std::pair<double, PendingRuns>>> missing;  // by phi

  const std::vector<ShearBandPoint>& points() const;  // [] without bands
};

// Their tables (wetgran/support/document.h): the OpenAPI components Fit, FitList and ShearBands.
const document::Table<FitAnswer>& document_table(document::Tag<FitAnswer>);
const document::Table<FitAnswers>& document_table(document::Tag<FitAnswers>);
const document::Table<ShearBandsAnswer>& document_table(document::Tag<ShearBandsAnswer>);

nlohmann::json to_json(const FitAnswer& a);
FitAnswer fit_answer_from_json(const nlohmann::json& j);
FitAnswers fit_answers_from_json(const nlohmann::json& j);
nlohmann::json to_json(const ShearBandsAnswer& a);
ShearBandsAnswer shear_bands_answer_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
