// Handler of /v1/stress-flow: the flow curve under stress control of one point (docs/analysis.md, Stress
// runs), the document `wgsim fit --stress` writes for the same runs. The stress runs are read from their
// stored results (a few summary numbers each); the rate-controlled fit beside it is fitted from the stored
// digests of the point's shear runs (shear_runs_beside.h) under the default analysis options, as plain
// `wgsim fit` fits them. Computed on every request.
#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "store/ingest.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "http/query.h"
#include "api/run_filter_query.h"
#include "api/run_selection.h"
#include "api/shear_runs_beside.h"
#include "store/store.h"
#include "wetgran/analysis.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

// The stress digests of the done stress runs the run selection takes; a stored result that does not read as
// a stress run is left out with a warning naming the run.
std::vector<analysis::StressDigest> stress_digests(Store& store, const RunFilter& f, std::vector<std::string>& warnings) {
  std::vector<analysis::StressDigest> out;
  for (const auto& r : select_done_runs(store, f).runs) {
    auto blob = store.blobs().result(r.id);
    if (!blob) continue;
    try {
      out.push_back(analysis::stress_digest_from_result(nlohmann::json::parse(blob_text(*blob)), r.id));
    } catch (const std::exception& e) {
      warnings.push_back("run " + r.id + " left out: " + e.what());
    }
  }
  return out;
}

}  // namespace

HttpResponse Api::stress_flow(const Query& q) const {
  analysis::PointKey key;
  key.phi = q.required_parameter(run_parameter("phi")).get<double>();
  key.eps = q.required_parameter(run_parameter("eps")).get<double>();
  key.L = q.required_parameter(run_parameter("L")).get<double>();
  RunFilter f = run_filter_from_query(q);
  f.protocol = Protocol::Stress;
  RunFilter any_state = f;
  any_state.state.reset();
  if (store_.runs().list_runs(any_state, 0, 1).empty())
    throw not_found("no stress runs at phi=" + q.text("phi").value() + ", eps=" + q.text("eps").value() +
                        ", L=" + q.text("L").value(),
                    "phi", "a point with submitted stress runs (see GET /v1/runs?protocol=stress&phi=&eps=&L=)");
  std::vector<std::string> warnings;
  const auto runs = stress_digests(store_, f, warnings);
  analysis::StressFlowCurve c = analysis::stress_flow_curve(key, runs);
  analysis::add_shear_fit(c, shear_digests_beside(store_, key, f), analysis::FitOptions{});
  c.warnings.insert(c.warnings.end(), warnings.begin(), warnings.end());
  return json_response(200, to_json(c));
}

}  // namespace wetgran::server
