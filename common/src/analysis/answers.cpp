#include "wetgran/analysis/answers.h"

#include <nlohmann/json.hpp>

#include "analysis/json_read.h"
#include "wetgran/units.h"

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

const document::Table<PendingRuns::AtRate>& document_table(document::Tag<PendingRuns::AtRate>) {
  using R = PendingRuns::AtRate;
  using document::field;
  static const document::Table<R> t{"",
                                    "the runs not done yet at one shear rate",
                                    {field("shear_rate", &R::shear_rate, units::kShearRateUnit, "the shear rate"),
                                     field("queued", &R::queued, "", "runs queued"),
                                     field("running", &R::running, "", "runs running")}};
  return t;
}

const document::Table<PendingRuns>& document_table(document::Tag<PendingRuns>) {
  using P = PendingRuns;
  using document::field;
  static const document::Table<P> t{"PendingRuns",
                                    "runs of a point not done yet",
                                    {field("queued", &P::queued, "", "runs queued"),
                                     field("running", &P::running, "", "runs running"),
                                     field("total", &P::total, "", "queued + running"),
                                     field("per_shear_rate", &P::per_shear_rate, "", "the same by shear rate")}};
  return t;
}

json to_json(const PendingRuns& p) { return document::write(p); }

PendingRuns pending_runs_from_json(const json& j, const std::string& path) {
  return document::read<PendingRuns>(j, path);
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
