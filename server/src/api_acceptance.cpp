// Handler of /v1/runs/{id}/acceptance: the uniform-shear filter's verdict on every snapshot of one done
// shear run under the filter options of the query (filter, threshold, window), computed from the stored result
// by the analysis library (analysis::snapshot_verdicts, the rule digest_run counts with).
#include <cmath>

#include <nlohmann/json.hpp>

#include "api.h"
#include "api_support.h"
#include "filter_query.h"
#include "wetgran/analysis/answers.h"
#include "ingest.h"
#include "problem.h"
#include "query.h"
#include "store.h"
#include "wetgran/analysis.h"
#include "wetgran/units.h"

namespace wetgran::server {
namespace {

// The stripe geometry of the run under the filter mode: centres, ideal profile, deviation scales.
nlohmann::json stripes_json(double shear_rate, double L, analysis::FilterMode mode) {
  nlohmann::json x = nlohmann::json::array(), ideal = nlohmann::json::array(), scale = nlohmann::json::array();
  for (int k = 0; k < units::kStripes; ++k) {
    x.push_back(analysis::stripe_centre(k, L));
    ideal.push_back(analysis::ideal_stripe_velocity(k, shear_rate, L));
    scale.push_back(analysis::stripe_scale(k, shear_rate, L, mode));
  }
  return {{"x", std::move(x)}, {"ideal_v_y", std::move(ideal)}, {"scale", std::move(scale)}};
}

// A number, or null when it is not finite (JSON has no infinity).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json verdict_json(std::size_t index, const analysis::SnapshotVerdict& v) {
  nlohmann::json j;
  j["index"] = index;
  j["strain"] = v.strain;
  j["judged"] = v.judged;
  if (!v.judged) {
    j["accepted"] = nullptr;
    return j;
  }
  j["accepted"] = v.accepted;
  j["max_deviation"] = finite_or_null(v.max_deviation);
  j["v_y"] = v.v_y;
  nlohmann::json dev = nlohmann::json::array();
  for (double d : v.deviation) dev.push_back(finite_or_null(d));
  j["deviation"] = std::move(dev);
  return j;
}

}  // namespace

HttpResponse Api::acceptance(const Query& q, const std::string& id) const {
  check_run_id(id);
  const analysis::FilterOptions filter = filter_from_query(q);
  const auto row = store_.get_run(id);
  if (!row) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  if (row->protocol != Protocol::Shear)
    throw unprocessable("run " + id + " is a " + to_string(row->protocol) +
                            " run: the uniform-shear filter judges the snapshots of shear runs only (cosine runs "
                            "are analysed by the critical-force analysis)",
                        "id", "the id of a shear run");
  auto blob = store_.result(id);
  if (!blob)
    throw conflict("run " + id + " is " + std::string(to_string(row->state)) + "; it has no result to judge yet",
                   "state", "done");
  const nlohmann::json result = nlohmann::json::parse(blob_text(*blob));
  std::vector<analysis::SnapshotVerdict> verdicts;
  try {
    verdicts = analysis::snapshot_verdicts(result, filter);
  } catch (const ValidationError& e) {
    // The stored result lacks what the filter reads (profiles or window averages were off for this run).
    throw unprocessable("run " + id + " cannot be judged with these options: " + e.what(),
                        filter.use_window ? "window" : "id",
                        filter.use_window ? "false (the run kept no window averages)" : "a run with profiles on");
  }
  const auto& params = result.at("params");
  nlohmann::json snaps = nlohmann::json::array();
  int accepted = 0, rejected = 0, skipped = 0;
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    const auto& v = verdicts[i];
    if (!v.judged)
      ++skipped;
    else if (v.accepted)
      ++accepted;
    else
      ++rejected;
    snaps.push_back(verdict_json(i, v));
  }
  nlohmann::json j;
  j["id"] = id;
  j["params"] = params;
  j["N"] = result.value("N", 0);
  j["filter"] = analysis::filter_echo_json(filter);
  j["stripes"] = stripes_json(params.at("shear_rate").get<double>(), params.at("L").get<double>(), filter.mode);
  j["snapshots"] = std::move(snaps);
  j["accepted"] = accepted;
  j["rejected"] = rejected;
  j["skipped"] = skipped;
  j["total"] = accepted + rejected;
  return json_response(200, j);
}

}  // namespace wetgran::server
