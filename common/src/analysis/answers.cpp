#include "wetgran/analysis/answers.h"

#include <nlohmann/json.hpp>

#include "analysis/json_read.h"

namespace wetgran::analysis {

using nlohmann::json;
namespace jr = json_read;

namespace {

FilterOptions filter_echo_from_json(const json& parent, const std::string& path) {
  const json& f = jr::object(parent, "filter", path);
  const std::string where = jr::join(path, "filter");
  FilterOptions opt;
  opt.mode = filter_mode_from_string(jr::string(f, "mode", where));
  opt.threshold = jr::number(f, "threshold", where);
  opt.use_window = jr::boolean(f, "window", where);
  validate(opt);
  return opt;
}

// The document inside an answer, with the filter in the document's own form.
json with_document_filter(const json& j, const FilterOptions& filter) {
  json doc = j;
  doc["filter"] = to_json(filter);
  return doc;
}

std::optional<int> optional_count(const json& j, const char* key, const std::string& path) {
  if (!j.contains(key)) return std::nullopt;
  return jr::integer<int>(j, key, path);
}

}  // namespace

json filter_echo_json(const FilterOptions& f) {
  return {{"mode", to_string(f.mode)}, {"threshold", f.threshold}, {"window", f.use_window}};
}

json to_json(const PendingRuns& p) {
  json rates = json::array();
  for (const auto& r : p.per_shear_rate)
    rates.push_back({{"shear_rate", r.shear_rate}, {"queued", r.queued}, {"running", r.running}});
  return {{"queued", p.queued}, {"running", p.running}, {"total", p.total}, {"per_shear_rate", std::move(rates)}};
}

PendingRuns pending_runs_from_json(const json& j, const std::string& path) {
  PendingRuns p;
  p.queued = jr::integer<int>(j, "queued", path);
  p.running = jr::integer<int>(j, "running", path);
  p.total = jr::integer<int>(j, "total", path);
  const json& rates = jr::array(j, "per_shear_rate", path);
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const std::string at = jr::at(path, "per_shear_rate", i);
    p.per_shear_rate.push_back({jr::number(rates[i], "shear_rate", at), jr::integer<int>(rates[i], "queued", at),
                                jr::integer<int>(rates[i], "running", at)});
  }
  return p;
}

json to_json(const FitAnswer& a) {
  json j;
  if (a.fit) {
    j = to_json(*a.fit);
  } else {
    j["error"] = a.error;
    j["sigma_a"] = nullptr;
    j["sigma_a_err"] = nullptr;
    j["components"] = nullptr;
  }
  j["phi"] = a.phi;
  j["eps"] = a.eps;
  j["L"] = a.L;
  j["filter"] = filter_echo_json(a.filter);
  if (a.runs_done) j["runs_done"] = *a.runs_done;
  if (a.missing) {
    j["missing"] = to_json(*a.missing);
    j["complete"] = a.missing->total == 0;
  }
  return j;
}

FitAnswer fit_answer_from_json(const json& j) {
  const std::string top;
  FitAnswer a;
  a.phi = jr::number(j, "phi", top);
  a.eps = jr::number(j, "eps", top);
  a.L = jr::number(j, "L", top);
  a.filter = filter_echo_from_json(j, top);
  if (auto error = jr::optional_string(j, "error", top))
    a.error = *error;
  else
    a.fit = fit_from_json(with_document_filter(j, a.filter));
  a.runs_done = optional_count(j, "runs_done", top);
  if (j.contains("missing")) a.missing = pending_runs_from_json(jr::object(j, "missing", top), "missing");
  return a;
}

FitAnswers fit_answers_from_json(const json& j) {
  const std::string top;
  FitAnswers out;
  out.eps = jr::number(j, "eps", top);
  out.L = jr::number(j, "L", top);
  out.filter = filter_echo_from_json(j, top);
  const json& fits = jr::array(j, "fits", top);
  for (std::size_t i = 0; i < fits.size(); ++i) {
    try {
      out.fits.push_back(fit_answer_from_json(fits[i]));
    } catch (const ValidationError& e) {
      throw ValidationError(jr::at(top, "fits", i) + "." + e.field(), e.detail(), e.allowed());
    }
  }
  return out;
}

const std::vector<ShearBandPoint>& ShearBandsAnswer::points() const {
  static const std::vector<ShearBandPoint> none;
  return bands ? bands->points : none;
}

json to_json(const ShearBandsAnswer& a) {
  json j;
  if (a.bands)
    j = to_json(*a.bands);
  else if (a.error)
    j["error"] = *a.error;
  else
    j["points"] = json::array();
  if (a.runs_done) j["runs_done"] = *a.runs_done;
  j["eps"] = a.eps;
  j["L"] = a.L;
  j["filter"] = filter_echo_json(a.filter);
  if (a.missing) {
    json miss = json::array();
    int total = 0;
    for (const auto& [phi, m] : *a.missing) {
      json e = to_json(m);
      e["phi"] = phi;
      miss.push_back(std::move(e));
      total += m.total;
    }
    j["missing"] = std::move(miss);
    j["complete"] = total == 0;
  }
  return j;
}

ShearBandsAnswer shear_bands_answer_from_json(const json& j) {
  const std::string top;
  ShearBandsAnswer a;
  a.eps = jr::number(j, "eps", top);
  a.L = jr::number(j, "L", top);
  a.filter = filter_echo_from_json(j, top);
  a.error = jr::optional_string(j, "error", top);
  if (!a.error) {
    if (j.contains("schema_version"))
      a.bands = shear_bands_from_json(with_document_filter(j, a.filter));
    else if (!jr::array(j, "points", top).empty())
      throw ValidationError("schema_version", "is missing", "");
  }
  a.runs_done = optional_count(j, "runs_done", top);
  if (j.contains("missing")) {
    const json& miss = jr::array(j, "missing", top);
    a.missing.emplace();
    for (std::size_t i = 0; i < miss.size(); ++i) {
      const std::string at = jr::at(top, "missing", i);
      a.missing->emplace_back(jr::number(miss[i], "phi", at), pending_runs_from_json(miss[i], at));
    }
  }
  return a;
}

}  // namespace wetgran::analysis
