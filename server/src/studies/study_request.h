// A study's request (POST /v1/studies, docs/api.md, Studies): the point with the shear protocol's fixed run
// options, the target precision of sigma_a, the CPU budget, the starting design and the analysis options.
// The daemon reads the stored request with the same parser, so a study is planned from what was accepted.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/study_planner.h"
#include "wetgran/field_range.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

// The ranges and defaults of a study's own fields (the run options are the run-parameter table's).
inline constexpr FieldRange kStudyRelErrRange{0, 1, true, false};    // target.sigma_a_rel_err
inline constexpr FieldRange kStudyAbsErrRange{0, 1e3, true, false};  // target.sigma_a_abs_err, F_c/D
inline constexpr FieldRange kStudyBudgetRange{0, 1e8, true, false};  // budget.cpu_seconds, s
inline constexpr int kStudySeedsMin = 2, kStudySeedsMax = 100;       // design.seeds_per_rate
inline constexpr int kStudyDefaultSeeds = 3;
// design.first_seed: the starting design's seeds are first_seed .. first_seed + seeds_per_rate - 1, and the
// seeds added at a rate continue after the rate's highest; the maximum leaves the run parameter seed's
// range (up to 2^53) room for them.
inline constexpr std::uint64_t kStudyDefaultFirstSeed = 1;
inline constexpr std::uint64_t kStudyFirstSeedMin = 0, kStudyFirstSeedMax = 1'000'000'000'000'000;
// design.strategy "uniform" adds seeds at the starting rates only, and the quadratic law's test needs 3.
inline constexpr std::size_t kStudyUniformRatesMin = 3;
inline constexpr std::size_t kStudyRatesMin = 2, kStudyRatesMax = 20;  // design.shear_rates
// The starting design of docs/validation.md and scripts/main-job.sh.
inline const std::vector<double> kStudyDefaultRates = {0.02, 0.05, 0.1};

// The kinds of study (the request's "kind"): sigma_a (the default) measures sigma_a to a target error;
// critical_force brackets F_c (critical_study_request.h).
enum class StudyKind { SigmaA, CriticalForce };
inline constexpr char kStudyKindSigmaA[] = "sigma_a";
inline constexpr char kStudyKindCriticalForce[] = "critical_force";
// Throws ApiError 422 naming "kind" for another value.
StudyKind study_kind_of(const nlohmann::json& body);

struct StudyRequest {
  nlohmann::json point;  // the run parameters besides shear_rate and seed
  analysis::StudyTarget target;
  double budget_cpu_seconds = 0;
  std::vector<double> shear_rates;  // the starting design, ascending
  int seeds_per_rate = kStudyDefaultSeeds;
  std::uint64_t first_seed = kStudyDefaultFirstSeed;
  analysis::StudyStrategy strategy = analysis::StudyStrategy::Planned;  // how runs are added (study_planner.h)
  analysis::FilterOptions filter;   // the analysis options' uniform-shear filter
  nlohmann::json analysis = nlohmann::json::object();  // the analysis options as posted
  int priority = 0;
};

// Throws ApiError (400 for a protocol other than shear, 422 for a bad field) or ValidationError naming the
// field ("point.phi", "target.sigma_a_rel_err", ...).
StudyRequest study_request_from_json(const nlohmann::json& body);

// The run of the study at a shear rate and seed: the point's parameters with those two, validated.
RunSpec study_run_spec(const StudyRequest& study, double shear_rate, std::uint64_t seed);

// Every run of the starting design (rates x seeds first_seed .. first_seed + seeds_per_rate - 1).
std::vector<RunSpec> study_starting_runs(const StudyRequest& study);

}  // namespace wetgran::server
