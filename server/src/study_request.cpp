#include "study_request.h"

#include <algorithm>

#include "api_support.h"
#include "problem.h"
#include "wetgran/analysis/analysis_request.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

const nlohmann::json& object_member(const nlohmann::json& body, const char* key, bool required) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  auto it = body.find(key);
  if (it == body.end()) {
    if (required) throw unprocessable(std::string("a study needs '") + key + "' (an object)", key, "an object");
    return kEmpty;
  }
  if (!it->is_object()) throw unprocessable(std::string("'") + key + "' must be an object", key, "an object");
  return *it;
}

void refuse_unknown(const nlohmann::json& object, const std::string& prefix, std::initializer_list<const char*> known) {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string names;
      for (const char* k : known) names += (names.empty() ? "" : ", ") + std::string(k);
      throw unprocessable(prefix + key + " is not a field of " + (prefix.empty() ? "a study" : prefix.substr(0, prefix.size() - 1)),
                          prefix + key, names);
    }
  }
}

double number_in(const nlohmann::json& v, const std::string& field, const FieldRange& range) {
  if (!v.is_number() || !range.contains(v.get<double>()))
    throw unprocessable(field + " = " + v.dump() + " is out of range", field, range.text());
  return v.get<double>();
}

}  // namespace

StudyRequest study_request_from_json(const nlohmann::json& body) {
  refuse_unknown(body, "", {"point", "target", "budget", "design", "analysis", "priority"});
  StudyRequest s;
  s.point = object_member(body, "point", true);
  if (auto p = s.point.find("protocol"); p != s.point.end() && *p != "shear")
    throw bad_request("a study runs the shear protocol only, not " + p->dump(), "point.protocol", "\"shear\"");
  for (const char* own : {"shear_rate", "seed"})
    if (s.point.contains(own))
      throw unprocessable(std::string("point.") + own + ": the study chooses shear rates and seeds (design)",
                          std::string("point.") + own, "absent; see design.shear_rates, design.seeds_per_rate");
  s.point.erase("protocol");

  const nlohmann::json& target = object_member(body, "target", true);
  refuse_unknown(target, "target.", {"sigma_a_rel_err", "sigma_a_abs_err"});
  if (target.size() != 1)
    throw unprocessable("target needs exactly one of sigma_a_rel_err, sigma_a_abs_err", "target",
                        "sigma_a_rel_err " + kStudyRelErrRange.text() + " or sigma_a_abs_err " + kStudyAbsErrRange.text());
  if (target.contains("sigma_a_rel_err"))
    s.target = {analysis::StudyTargetKind::Relative,
                number_in(target["sigma_a_rel_err"], "target.sigma_a_rel_err", kStudyRelErrRange)};
  else
    s.target = {analysis::StudyTargetKind::Absolute,
                number_in(target["sigma_a_abs_err"], "target.sigma_a_abs_err", kStudyAbsErrRange)};

  const nlohmann::json& budget = object_member(body, "budget", true);
  refuse_unknown(budget, "budget.", {"cpu_seconds"});
  if (!budget.contains("cpu_seconds"))
    throw unprocessable("budget needs cpu_seconds", "budget.cpu_seconds", kStudyBudgetRange.text());
  s.budget_cpu_seconds = number_in(budget["cpu_seconds"], "budget.cpu_seconds", kStudyBudgetRange);

  const nlohmann::json& design = object_member(body, "design", false);
  refuse_unknown(design, "design.", {"shear_rates", "seeds_per_rate", "first_seed", "strategy"});
  s.shear_rates = kStudyDefaultRates;
  if (auto it = design.find("shear_rates"); it != design.end()) {
    const std::string allowed = std::to_string(kStudyRatesMin) + " to " + std::to_string(kStudyRatesMax) +
                                " distinct shear rates, each " + run_parameter("shear_rate").allowed() + " and > 0";
    if (!it->is_array() || it->size() < kStudyRatesMin || it->size() > kStudyRatesMax)
      throw unprocessable("design.shear_rates must be a list of shear rates", "design.shear_rates", allowed);
    s.shear_rates.clear();
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string field = "design.shear_rates[" + std::to_string(i) + "]";
      const auto& v = (*it)[i];
      if (!v.is_number() || !(v.get<double>() > 0)) throw unprocessable(field + " must be a positive number", field, allowed);
      try {
        s.shear_rates.push_back(run_parameter("shear_rate").read(v).get<double>());
      } catch (const ValidationError& e) {
        throw ValidationError(field, e.detail(), allowed);
      }
    }
    std::sort(s.shear_rates.begin(), s.shear_rates.end());
    if (std::adjacent_find(s.shear_rates.begin(), s.shear_rates.end()) != s.shear_rates.end())
      throw unprocessable("design.shear_rates lists a rate twice", "design.shear_rates", allowed);
  }
  if (auto it = design.find("seeds_per_rate"); it != design.end()) {
    const std::string allowed = "integer [" + std::to_string(kStudySeedsMin) + ", " + std::to_string(kStudySeedsMax) + "]";
    if (!it->is_number_integer() || it->get<long long>() < kStudySeedsMin || it->get<long long>() > kStudySeedsMax)
      throw unprocessable("design.seeds_per_rate = " + it->dump() + " is out of range", "design.seeds_per_rate", allowed);
    s.seeds_per_rate = it->get<int>();
  }
  if (auto it = design.find("first_seed"); it != design.end()) {
    const std::string allowed =
        "integer [" + std::to_string(kStudyFirstSeedMin) + ", " + format_number(double(kStudyFirstSeedMax)) + "]";
    // A JSON integer is unsigned when parsed from text and signed when built as an int; both are accepted.
    const bool in_range = it->is_number_unsigned()
                              ? it->get<std::uint64_t>() <= kStudyFirstSeedMax
                              : it->is_number_integer() && it->get<long long>() >= 0 &&
                                    std::uint64_t(it->get<long long>()) <= kStudyFirstSeedMax;
    if (!in_range)
      throw unprocessable("design.first_seed = " + it->dump() + " is out of range", "design.first_seed", allowed);
    s.first_seed = it->is_number_unsigned() ? it->get<std::uint64_t>() : std::uint64_t(it->get<long long>());
  }
  if (auto it = design.find("strategy"); it != design.end()) {
    const auto strategy = it->is_string() ? analysis::study_strategy_from_string(it->get<std::string>()) : std::nullopt;
    if (!strategy)
      throw unprocessable("design.strategy = " + it->dump() + " is not a strategy", "design.strategy",
                          "\"planned\" or \"uniform\"");
    s.strategy = *strategy;
  }
  if (s.strategy == analysis::StudyStrategy::Uniform && s.shear_rates.size() < kStudyUniformRatesMin)
    throw unprocessable("design.strategy \"uniform\" adds seeds at the starting rates only and needs " +
                            std::to_string(kStudyUniformRatesMin) + " or more of them",
                        "design.shear_rates", std::to_string(kStudyUniformRatesMin) + " to " +
                                                  std::to_string(kStudyRatesMax) + " distinct shear rates");

  s.analysis = object_member(body, "analysis", false);
  try {
    s.filter = analysis::fit_options_from(s.analysis).filter;
  } catch (const ValidationError& e) {
    throw ValidationError("analysis." + e.field(), e.detail(), e.allowed());
  }
  if (auto it = body.find("priority"); it != body.end()) {
    nlohmann::json p = {{"priority", *it}};
    s.priority = take_priority(p);
  }
  study_run_spec(s, s.shear_rates.front(), s.first_seed);  // the point's fields, checked once with a real rate and seed
  return s;
}

RunSpec study_run_spec(const StudyRequest& study, double shear_rate, std::uint64_t seed) {
  nlohmann::json j = study.point;
  j["protocol"] = "shear";
  j["shear_rate"] = shear_rate;
  j["seed"] = seed;
  try {
    return run_spec_from_json(j);
  } catch (const ValidationError& e) {
    const bool own = e.field() == "shear_rate" || e.field() == "seed";
    throw ValidationError(own ? e.field() : "point." + e.field(), e.detail(), e.allowed());
  }
}

std::vector<RunSpec> study_starting_runs(const StudyRequest& study) {
  std::vector<RunSpec> out;
  for (double rate : study.shear_rates)
    for (int k = 0; k < study.seeds_per_rate; ++k) out.push_back(study_run_spec(study, rate, study.first_seed + k));
  return out;
}

}  // namespace wetgran::server
