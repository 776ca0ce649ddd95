// Handler of /v1/runs/{id}/acceptance: the uniform-shear filter's verdict on every snapshot of one done
// shear run under the filter options of the query (filter, threshold, window), computed from the stored result
// by the analysis library (analysis::snapshot_verdicts, the rule digest_run counts with). The result is decoded
// a batch of snapshots at a time (snapshot_batches.h), and the response holds a place in the pool of large
// responses (large_responses.h) from before the decode until it is sent.
#include <cmath>

#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "api/filter_query.h"
#include "wetgran/analysis/answers.h"
#include "store/ingest.h"
#include "http/problem.h"
#include "http/query.h"
#include "api/snapshot_batches.h"
#include "store/store.h"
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
  const auto hold = large_response_hold();  // taken before the result is decoded, kept until the body is sent
  std::vector<analysis::SnapshotVerdict> verdicts;
  const auto judge = [&](const nlohmann::json& params, nlohmann::json& snapshots) {
    try {
      const auto batch = analysis::snapshot_verdicts(verdict_input(params, snapshots), filter);
      verdicts.insert(verdicts.end(), batch.begin(), batch.end());
    } catch (const ValidationError& e) {
      // The stored result lacks what the filter reads (profiles or window averages were off for this run).
      throw unprocessable("run " + id + " cannot be judged with these options: " + e.what(),
                          filter.use_window ? "window" : "id",
                          filter.use_window ? "false (the run kept no window averages)" : "a run with profiles on");
    }
  };
  const nlohmann::json result = decode_in_snapshot_batches(blob_text(*blob), kSnapshotBatch, judge);
  const auto& params = result.at("params");
  int accepted = 0, rejected = 0, skipped = 0;
  for (const auto& v : verdicts) {
    if (!v.judged)
      ++skipped;
    else if (v.accepted)
      ++accepted;
    else
      ++rejected;
  }
  // The body is written as text, a snapshot's verdict at a time, with the keys in the order the JSON
  // library writes an object's (sorted): a DOM of every verdict would be several times the text.
  std::string body = "{";
  const auto field = [&body](const char* name, const nlohmann::json& value) {
    if (body.size() > 1) body += ',';
    body += '"';
    body += name;
    body += "\":";
    body += value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  };
  field("N", result.value("N", 0));
  field("accepted", accepted);
  field("filter", analysis::filter_echo_json(filter));
  field("id", id);
  field("params", params);
  field("rejected", rejected);
  field("skipped", skipped);
  body += ",\"snapshots\":[";
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    if (i) body += ',';
    body += verdict_json(i, verdicts[i]).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  body += ']';
  field("stripes", stripes_json(params.at("shear_rate").get<double>(), params.at("L").get<double>(), filter.mode));
  field("total", accepted + rejected);
  body += '}';
  HttpResponse r;
  r.content_type = "application/json";
  r.body = std::move(body);
  r.hold = hold;
  return r;
}

}  // namespace wetgran::server
