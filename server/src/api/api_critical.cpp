// Handlers of /v1/critical-forces and /v1/universality: the critical-force analysis of the cosine runs
// (docs/analysis.md, Critical force and universality) on the cosine digests stored at ingest, with nu_shear
// from the shear runs of the same (phi, eps, L) when the store has them. Computed on every request: a point's
// cosine digests are a few numbers per run and its shear fit needs no bootstrap, so this takes milliseconds.
#include <algorithm>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "http/query.h"
#include "api/run_filter_query.h"
#include "api/run_selection.h"
#include "api/shear_runs_beside.h"
#include "store/store.h"
#include "wetgran/analysis.h"
#include "wetgran/analysis/model_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

// The run filters of the query (run_filter_query.h), for the cosine runs; universality takes no phi or eps.
RunFilter cosine_filter(const Query& q) {
  RunFilter f = run_filter_from_query(q);
  f.protocol = Protocol::Cosine;
  return f;
}

// nu_shear of a point: the shear fit's gamma-dot -> 0 nu under the default analysis options, from the shear
// runs beside the cosine runs (shear_runs_beside.h; no bootstrap, which nu does not use). Without it, a
// warning says why (also when the store has no shear run at the point).
std::optional<analysis::ShearNu> shear_nu_at(Store& store, const analysis::PointKey& key, const RunFilter& cosine,
                                             std::vector<std::string>& warnings) {
  analysis::FitOptions opt;
  opt.bootstrap_replicas = 0;
  const std::vector<analysis::RunDigest> runs = shear_digests_beside(store, key, cosine);
  if (runs.empty()) warnings.push_back("nu_shear: no done shear run at this point");
  return analysis::shear_nu_of_runs(runs, opt, warnings);
}

// The model options (model_options.h) of each run the selection takes, by run id, as canonical JSON.
std::map<std::string, std::string> models_of(const SelectedRuns& selected) {
  std::map<std::string, std::string> out;
  for (const auto& r : selected.runs) out[r.id] = analysis::model_options(r.params).dump();
  return out;
}

// One point's critical force: its cosine runs of one model (model_options.h), with nu_shear from the shear
// runs of the same model.
analysis::CriticalForce point(Store& store, const analysis::CosinePointGroup& g, const RunFilter& f,
                              const std::map<std::string, std::string>& model_of) {
  const analysis::ModelChoice m = analysis::choose_model(g.runs, [&](const analysis::CosineDigest& d) {
    const auto it = model_of.find(d.id);
    return it == model_of.end() ? std::string() : it->second;
  }, g.key.eps);
  RunFilter beside = f;
  for (const auto& option : m.model.items()) {
    const std::string name = option.key();
    if (std::none_of(f.params.begin(), f.params.end(), [&](const auto& p) { return p.first == name; }))
      beside.params.emplace_back(name, option.value());
  }
  std::vector<std::string> shear_warnings;
  const auto nu = shear_nu_at(store, g.key, beside, shear_warnings);
  analysis::CriticalForce c = analysis::critical_force(m.runs, nu);
  c.warnings.insert(c.warnings.end(), m.warnings.begin(), m.warnings.end());
  c.warnings.insert(c.warnings.end(), shear_warnings.begin(), shear_warnings.end());
  return c;
}

// The critical-force documents of every point with done cosine runs that the run selection takes.
std::vector<analysis::CriticalForce> critical_points(Store& store, const RunFilter& f) {
  const SelectedRuns selected = select_done_runs(store, f);
  std::vector<analysis::CosineDigest> digests;
  for (const auto& row : store.digest_rows().cosine_digests(f.phi, f.eps, f.L))
    if (selected.ids.count(row.id)) digests.push_back(analysis::cosine_digest_from_json(nlohmann::json::parse(row.json)));
  const auto model_of = models_of(selected);
  std::vector<analysis::CriticalForce> out;
  for (const auto& g : analysis::group_by_point(digests)) out.push_back(point(store, g, f, model_of));
  return out;
}

}  // namespace

HttpResponse Api::critical_forces(const Query& q) const {
  const RunFilter f = cosine_filter(q);
  nlohmann::json points = nlohmann::json::array();
  for (const auto& c : critical_points(store_, f)) points.push_back(to_json(c));
  return json_response(200, {{"points", std::move(points)}});
}

HttpResponse Api::universality(const Query& q) const {
  const RunFilter f = cosine_filter(q);
  const auto points = critical_points(store_, f);
  return json_response(200, to_json(analysis::universality(points, f.L)));
}

}  // namespace wetgran::server
