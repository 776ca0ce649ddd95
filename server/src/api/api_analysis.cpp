// Handlers of /v1/fits and /v1/shear-bands: the analysis layer on the digests of shear runs stored at ingest
// (cosine runs have none and are not counted as missing), with the analysis options of `wgsim fit` (the
// analysis-option table). Digests for the default threshold are
// read from the store; another threshold recomputes them from the stored results (slower).
#include <chrono>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "api/api.h"
#include "daemon/analysis_caches.h"
#include "api/api_support.h"
#include "daemon/clock.h"
#include "api/filter_query.h"
#include "store/ingest.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "http/query.h"
#include "api/run_filter_query.h"
#include "exec/run_queue.h"
#include "api/run_selection.h"
#include "store/store.h"
#include "wetgran/analysis.h"
#include "wetgran/analysis/analysis_request.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/support/provenance.h"

namespace wetgran::server {
namespace {

struct Slice {
  double eps = 0, L = 0;
  std::optional<double> phi;
  analysis::FilterOptions filter;
  int bootstrap = 0;
  bool skip_sparse = false;
  bool mix_options = false;
  RunFilter runs;  // the run filters (run_filter_query.h): shear runs at (eps, L[, phi])
};

// The point (eps, L[, phi]: the run-parameter table's ranges) and the analysis options the route declares
// (the analysis-option table; absent ones take its defaults).
Slice parse_slice(const Query& q, bool with_phi, const std::vector<std::string>& options) {
  Slice s;
  s.eps = q.required_parameter(run_parameter("eps")).get<double>();
  s.L = q.required_parameter(run_parameter("L")).get<double>();
  if (with_phi)
    if (auto phi = q.parameter(run_parameter("phi"))) s.phi = phi->get<double>();
  const analysis::FitOptions opt = analysis_options_from_query(q, options);
  s.filter = opt.filter;
  s.bootstrap = opt.bootstrap_replicas;
  s.skip_sparse = opt.skip_sparse_rates;
  s.mix_options = opt.mix_options;
  s.runs = run_filter_from_query(q);
  s.runs.protocol = Protocol::Shear;
  return s;
}

// Cache key of the digests of a slice: filter, eps, L, the phi asked for (or all) and the run filters.
std::string slice_key(const Slice& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s|%d|%.17g|%.17g|%.17g|%.17g|", analysis::to_string(s.filter.mode).c_str(),
                s.filter.use_window ? 1 : 0, s.filter.threshold, s.eps, s.L, s.phi.value_or(-1.0));
  return buf + run_filter_key(s.runs);
}

// Digests of the done runs of the slice that the run selection takes (run_selection.h), grouped by phi.
// Stored digests serve the default threshold; another threshold recomputes them from the stored results (slower).
SliceDigests load_digests(Store& store, const Slice& s) {
  const SelectedRuns selected = select_done_runs(store, s.runs);
  SliceDigests out;
  for (const auto& r : selected.superseded) ++out.superseded[r.params.at("phi").get<double>()];
  if (s.filter.threshold == analysis::FilterOptions{}.threshold) {
    const int variant = digest_variant(s.filter.mode == analysis::FilterMode::Amplitude, s.filter.use_window);
    for (const auto& row : store.digest_rows().digests(variant, s.eps, s.L, s.phi))
      if (selected.ids.count(row.run_id))
        out.by_phi[row.phi].push_back(analysis::digest_from_json(nlohmann::json::parse(row.json)));
    return out;
  }
  for (const auto& r : selected.runs) {
    auto blob = store.blobs().result(r.id);
    if (!blob) continue;
    try {
      out.by_phi[r.params.at("phi").get<double>()].push_back(
          analysis::digest_run(nlohmann::json::parse(blob_text(*blob)), s.filter, r.id));
    } catch (const std::exception& e) {
      Log::debug("run " + r.id + ": no digest: " + e.what());
    }
  }
  return out;
}

// The runs not done yet per phi, of the runs the run filters select.
std::map<double, analysis::PendingRuns> missing_by_phi(Store& store, const Slice& s) {
  std::map<double, analysis::PendingRuns> out;
  for (const auto& p : store.runs().pending(s.runs)) {
    analysis::PendingRuns& m = out[p.phi];
    m.queued += p.queued;
    m.running += p.running;
    m.total += p.queued + p.running;
    m.per_shear_rate.push_back({p.shear_rate, p.queued, p.running});
  }
  return out;
}

// The fit of one phi from its digests (without the live "missing" part, so it can be cached).
nlohmann::json fit_document(double phi, const Slice& s, const std::vector<analysis::RunDigest>& runs,
                            int superseded) {
  analysis::FitAnswer a;
  a.phi = phi;
  a.eps = s.eps;
  a.L = s.L;
  a.filter = s.filter;
  a.runs_done = static_cast<int>(runs.size());
  analysis::FitOptions opt;
  opt.filter = s.filter;
  opt.bootstrap_replicas = s.bootstrap;
  opt.skip_sparse_rates = s.skip_sparse;
  opt.mix_options = s.mix_options;
  if (runs.empty()) {
    a.error = "no done runs yet";
    return to_json(a);
  }
  try {
    a.fit = analysis::fit_point(runs, opt);
    a.fit->runs.superseded = superseded;
  } catch (const std::exception& e) {
    a.error = e.what();
    const auto* insufficient = dynamic_cast<const analysis::InsufficientDataError*>(&e);
    if (insufficient && insufficient->sparse_rates())
      a.error += " (skip_sparse=true leaves such shear rates out of the fit)";
  }
  a.provenance = computed_provenance(system_now());  // when this cached fit was made
  return to_json(a);
}

// The live part of a cached answer: its runs still to come.
void add_missing(nlohmann::json& j, const analysis::PendingRuns& missing) {
  analysis::FitAnswer live;
  live.missing = missing;
  document::write_fields(live, {"missing", "complete"}, j);
}

const std::vector<analysis::RunDigest>& runs_at(const SliceDigests& d, double phi) {
  static const std::vector<analysis::RunDigest> none;
  auto it = d.by_phi.find(phi);
  return it == d.by_phi.end() ? none : it->second;
}

int superseded_at(const SliceDigests& d, double phi) {
  auto it = d.superseded.find(phi);
  return it == d.superseded.end() ? 0 : it->second;
}

}  // namespace

// Digests and documents are cached per slice until a run of the slice becomes done; the missing
// counts are read fresh on every request.
HttpResponse Api::fits(const Query& q) const {
  const Slice s = parse_slice(q, true, analysis_option_names());
  const auto generation = store_.digest_rows().slice_generation(s.eps, s.L);  // read before the data it validates
  const std::string key = slice_key(s);
  auto digests = caches_->digests.get(key, generation, [&] { return load_digests(store_, s); });
  auto missing = missing_by_phi(store_, s);
  auto fit_of = [&](double phi) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "|fit|%.17g|%d|%d|%d", phi, s.bootstrap, s.skip_sparse ? 1 : 0,
                  s.mix_options ? 1 : 0);
    auto doc = caches_->documents.get(key + buf, generation,
                                      [&] { return fit_document(phi, s, runs_at(*digests, phi), superseded_at(*digests, phi)); });
    nlohmann::json j = *doc;
    add_missing(j, missing.count(phi) ? missing[phi] : analysis::PendingRuns{});
    return j;
  };
  if (s.phi) {
    if (runs_at(*digests, *s.phi).empty() && !missing.count(*s.phi))
      throw not_found("no shear runs at phi=" + q.text("phi").value() + ", eps=" + q.text("eps").value() +
                          ", L=" + q.text("L").value(),
                      "phi", "a point with submitted shear runs (see GET /v1/runs?protocol=shear&eps=&L=)");
    return json_response(200, fit_of(*s.phi));
  }
  std::map<double, bool> phis;
  for (const auto& [phi, _] : digests->by_phi) phis[phi] = true;
  for (const auto& [phi, _] : missing) phis[phi] = true;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [phi, _] : phis) list.push_back(fit_of(phi));
  nlohmann::json j = nlohmann::json::object();
  document::write_fields(analysis::FitAnswers{s.eps, s.L, s.filter, {}}, {"eps", "L", "filter"}, j);
  j["fits"] = std::move(list);  // the FitList's points, each its cached answer with its live part
  return json_response(200, j);
}

HttpResponse Api::shear_bands(const Query& q) const {
  const Slice s = parse_slice(q, true, band_option_names());
  const auto generation = store_.digest_rows().slice_generation(s.eps, s.L);
  const std::string key = slice_key(s);
  auto digests = caches_->digests.get(key, generation, [&] { return load_digests(store_, s); });
  auto missing = missing_by_phi(store_, s);
  char buf[64];
  std::snprintf(buf, sizeof buf, "|bands|%.17g|%d", s.phi.value_or(-1.0), s.mix_options ? 1 : 0);
  auto doc = caches_->documents.get(key + buf, generation, [&] {
    std::vector<analysis::RunDigest> all;
    for (const auto& [phi, runs] : digests->by_phi)
      if (!s.phi || phi == *s.phi) all.insert(all.end(), runs.begin(), runs.end());
    analysis::ShearBandsAnswer a;
    a.eps = s.eps;
    a.L = s.L;
    a.filter = s.filter;
    a.runs_done = static_cast<int>(all.size());
    if (!all.empty()) {
      try {
        a.bands = analysis::shear_bands(all, s.filter, s.mix_options);
      } catch (const std::exception& e) {
        a.error = e.what();
      }
    }
    return to_json(a);
  });
  nlohmann::json j = *doc;
  analysis::ShearBandsAnswer live;
  live.missing.emplace(missing.begin(), missing.end());
  document::write_fields(live, {"missing", "complete"}, j);
  return json_response(200, j);
}

}  // namespace wetgran::server
