// Handler of /v1/runs/{id}/acceptance: the uniform-shear filter's verdict on every snapshot of one done
// shear run under the filter options of the query (filter, threshold, window), computed from the stored result
// by the analysis library (analysis::snapshot_verdicts, the rule digest_run counts with). The result is decoded
// a batch of snapshots at a time (snapshot_batches.h), and the response holds a place in the pool of large
// responses (large_responses.h) from before the decode until it is sent. The answer is the Acceptance document
// (acceptance_answer.h).
#include <nlohmann/json.hpp>

#include "api/acceptance_answer.h"
#include "api/api.h"
#include "api/api_support.h"
#include "api/filter_query.h"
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
AcceptanceStripes stripes_of(double shear_rate, double L, analysis::FilterMode mode) {
  AcceptanceStripes s;
  for (int k = 0; k < units::kStripes; ++k) {
    s.x.push_back(analysis::stripe_centre(k, L));
    s.ideal_v_y.push_back(analysis::ideal_stripe_velocity(k, shear_rate, L));
    s.scale.push_back(analysis::stripe_scale(k, shear_rate, L, mode));
  }
  return s;
}

AcceptanceVerdict verdict_of(std::size_t index, const analysis::SnapshotVerdict& v) {
  AcceptanceVerdict a;
  a.index = index;
  a.strain = v.strain;
  a.judged = v.judged;
  a.accepted = v.accepted;
  a.max_deviation = v.max_deviation;
  a.v_y.assign(v.v_y.begin(), v.v_y.end());
  a.deviation.assign(v.deviation.begin(), v.deviation.end());
  return a;
}

// The result's verdicts under `filter`, judged a batch of snapshots at a time; `result` gets the result
// without its snapshots.
std::vector<analysis::SnapshotVerdict> judged_snapshots(const std::string& id, const std::string& text,
                                                        const analysis::FilterOptions& filter, nlohmann::json& result) {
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
  result = decode_in_snapshot_batches(text, kSnapshotBatch, judge);
  return verdicts;
}

// The answer without its snapshots: the run, the filter, the stripes and the counts of the verdicts.
AcceptanceAnswer answer_head(const std::string& id, const nlohmann::json& result, const analysis::FilterOptions& filter,
                             const std::vector<analysis::SnapshotVerdict>& verdicts) {
  AcceptanceAnswer a;
  a.id = id;
  a.params = result.at("params");
  a.N = result.value("N", 0);
  a.filter = analysis::FilterEcho{filter};
  a.stripes = stripes_of(a.params.at("shear_rate").get<double>(), a.params.at("L").get<double>(), filter.mode);
  for (const auto& v : verdicts) {
    if (!v.judged)
      ++a.skipped;
    else if (v.accepted)
      ++a.accepted;
    else
      ++a.rejected;
  }
  a.total = a.accepted + a.rejected;
  return a;
}

}  // namespace

HttpResponse Api::acceptance(const Query& q, const std::string& id) const {
  check_run_id(id);
  const analysis::FilterOptions filter = filter_from_query(q);
  const auto row = store_.runs().get_run(id);
  if (!row) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  if (row->protocol != Protocol::Shear)
    throw unprocessable("run " + id + " is a " + to_string(row->protocol) +
                            " run: the uniform-shear filter judges the snapshots of shear runs only (cosine runs "
                            "are analysed by the critical-force analysis)",
                        "id", "the id of a shear run");
  auto blob = store_.blobs().result(id);
  if (!blob)
    throw conflict("run " + id + " is " + std::string(to_string(row->state)) + "; it has no result to judge yet",
                   "state", "done");
  const auto hold = large_response_hold();  // taken before the result is decoded, kept until the body is sent
  nlohmann::json result;
  const std::vector<analysis::SnapshotVerdict> verdicts = judged_snapshots(id, blob_text(*blob), filter, result);
  HttpResponse r;
  r.content_type = "application/json";
  r.body = acceptance_text(answer_head(id, result, filter, verdicts), verdicts.size(),
                           [&verdicts](std::size_t i) { return verdict_of(i, verdicts[i]); });
  r.hold = hold;
  return r;
}

}  // namespace wetgran::server
