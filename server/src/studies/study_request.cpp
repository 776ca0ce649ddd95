#include "studies/study_request.h"

#include <algorithm>

#include "api/api_support.h"
#include "http/problem.h"
#include "studies/study_fields.h"
#include "wetgran/analysis/analysis_request.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
StudyKind study_kind_of(const nlohmann::json& body) {
  const auto it = body.find("kind");
  if (it == body.end() || *it == kStudyKindSigmaA) return StudyKind::SigmaA;
  if (*it == kStudyKindCriticalForce) return StudyKind::CriticalForce;
  throw unprocessable("kind = " + it->dump() + " is not a kind of study", "kind",
                      "\"" + std::string(kStudyKindSigmaA) + "\" (the default) or \"" + kStudyKindCriticalForce + "\"");
}

namespace {

// The study's point: the shear protocol's parameters but the rate and seed, which the design chooses.
nlohmann::json study_point(const nlohmann::json& body) {
  nlohmann::json point = study_object_member(body, "point", true);
  if (auto p = point.find("protocol"); p != point.end() && *p != "shear")
    throw bad_request("a study runs the shear protocol only, not " + p->dump(), "point.protocol", "\"shear\"");
  for (const char* own : {"shear_rate", "seed"})
    if (point.contains(own))
      throw unprocessable(std::string("point.") + own + ": the study chooses shear rates and seeds (design)",
                          std::string("point.") + own, "absent; see design.shear_rates, design.seeds_per_rate");
  point.erase("protocol");
  return point;
}

// The target: exactly one of a relative and an absolute error of sigma_a.
analysis::StudyTarget study_target(const nlohmann::json& body) {
  const nlohmann::json& target = study_object_member(body, "target", true);
  refuse_unknown_members(target, "target.", {"sigma_a_rel_err", "sigma_a_abs_err"});
  if (target.size() != 1)
    throw unprocessable("target needs exactly one of sigma_a_rel_err, sigma_a_abs_err", "target",
                        "sigma_a_rel_err " + kStudyRelErrRange.text() + " or sigma_a_abs_err " + kStudyAbsErrRange.text());
  if (target.contains("sigma_a_rel_err"))
    return {analysis::StudyTargetKind::Relative,
            study_number_in(target["sigma_a_rel_err"], "target.sigma_a_rel_err", kStudyRelErrRange)};
  return {analysis::StudyTargetKind::Absolute,
          study_number_in(target["sigma_a_abs_err"], "target.sigma_a_abs_err", kStudyAbsErrRange)};
}

// design.shear_rates: distinct positive shear rates within the run parameter's range, in ascending order.
std::vector<double> study_shear_rates(const nlohmann::json& list) {
  const std::string allowed = std::to_string(kStudyRatesMin) + " to " + std::to_string(kStudyRatesMax) +
                              " distinct shear rates, each " + run_parameter("shear_rate").allowed() + " and > 0";
  if (!list.is_array() || list.size() < kStudyRatesMin || list.size() > kStudyRatesMax)
    throw unprocessable("design.shear_rates must be a list of shear rates", "design.shear_rates", allowed);
  std::vector<double> rates;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "design.shear_rates[" + std::to_string(i) + "]";
    const auto& v = list[i];
    if (!v.is_number() || !(v.get<double>() > 0)) throw unprocessable(field + " must be a positive number", field, allowed);
    try {
      rates.push_back(run_parameter("shear_rate").read(v).get<double>());
    } catch (const ValidationError& e) {
      throw ValidationError(field, e.detail(), allowed);
    }
  }
  std::sort(rates.begin(), rates.end());
  if (std::adjacent_find(rates.begin(), rates.end()) != rates.end())
    throw unprocessable("design.shear_rates lists a rate twice", "design.shear_rates", allowed);
  return rates;
}

// The design's members into `s` (absent ones keep their defaults); "uniform" needs enough starting rates.
void read_design(const nlohmann::json& body, StudyRequest& s) {
  const nlohmann::json& design = study_object_member(body, "design", false);
  refuse_unknown_members(design, "design.", {"shear_rates", "seeds_per_rate", "first_seed", "strategy"});
  s.shear_rates = kStudyDefaultRates;
  if (auto it = design.find("shear_rates"); it != design.end()) s.shear_rates = study_shear_rates(*it);
  if (auto it = design.find("seeds_per_rate"); it != design.end())
    s.seeds_per_rate = study_int_in(*it, "design.seeds_per_rate", kStudySeedsMin, kStudySeedsMax);
  if (auto it = design.find("first_seed"); it != design.end())
    s.first_seed = study_unsigned_in(*it, "design.first_seed", kStudyFirstSeedMax);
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
}

}  // namespace

StudyRequest study_request_from_json(const nlohmann::json& body) {
  refuse_unknown_members(body, "", {"kind", "point", "target", "budget", "design", "analysis", "priority"});
  if (study_kind_of(body) != StudyKind::SigmaA)
    throw unprocessable("not a sigma_a study", "kind", "\"" + std::string(kStudyKindSigmaA) + "\"");
  StudyRequest s;
  s.point = study_point(body);
  s.target = study_target(body);
  s.budget_cpu_seconds = study_budget(body, kStudyBudgetRange);
  read_design(body, s);

  s.analysis = study_object_member(body, "analysis", false);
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
