#include "studies/study_admission.h"

#include <algorithm>
#include <cmath>

#include "http/problem.h"
#include "wetgran/run/run_cost.h"

namespace wetgran::server {
namespace {

// A field of a run or a sweep as the study request names it: the seeds are the design's, the rest the point's.
std::string study_field(const std::string& field) {
  if (field.empty()) return field;
  if (field == "seeds") return "design.seeds_per_rate";
  return "point." + field;
}

// v rounded up to 3 significant digits: a budget of that much pays for v.
double round_up3(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return std::ceil(v / unit) * unit;
}

}  // namespace

void admit_study(const StudyRequest& study, const std::vector<RunSpec>& starting, const AdmissionLimits& limits) {
  admit_study_start(study.budget_cpu_seconds, starting,
                    std::to_string(study.shear_rates.size()) + " shear rates x " + std::to_string(study.seeds_per_rate) +
                        " seeds",
                    "fewer shear rates or seeds, a shorter point.strain, a smaller point.L", limits);
}

void admit_study_start(double budget_cpu_seconds, const std::vector<RunSpec>& starting, const std::string& design_text,
                       const std::string& smaller, const AdmissionLimits& limits) {
  const double cap = std::min(kStudyBudgetRange.hi, limits.max_sweep_cpu_seconds);
  const std::string budget_allowed = "(0, " + format_number(cap) + "] CPU-seconds";
  if (budget_cpu_seconds > limits.max_sweep_cpu_seconds)
    throw unprocessable("budget.cpu_seconds = " + format_number(budget_cpu_seconds) +
                            " is more than this daemon's limit of " + format_number(limits.max_sweep_cpu_seconds) +
                            " CPU-seconds for a sweep (--max-sweep-cpu), which also caps a study",
                        "budget.cpu_seconds", budget_allowed);
  try {
    admit_sweep(starting, limits);
  } catch (const ApiError& e) {
    throw ApiError(e.status(), e.slug(), "the starting design: " + e.detail(), study_field(e.field()), e.allowed());
  }
  double design = 0;
  for (const auto& s : starting) design += estimate_cost(s).cpu_seconds;
  if (design > budget_cpu_seconds) {
    const double least = round_up3(design);
    throw unprocessable("the starting design (" + design_text + ") is estimated to need " + format_number(design, 3) +
                            " CPU-seconds, more than the budget of " + format_number(budget_cpu_seconds) +
                            "; raise budget.cpu_seconds or make the design smaller (" + smaller + ")",
                        "budget.cpu_seconds",
                        least <= cap ? "[" + format_number(least) + ", " + format_number(cap) +
                                           "] CPU-seconds for this starting design"
                                     : "none for this starting design: make it smaller");
  }
}

void admit_study_batch(const std::vector<RunSpec>& runs_so_far, const std::vector<RunSpec>& added,
                       const AdmissionLimits& limits) {
  std::vector<RunSpec> all = runs_so_far;
  all.insert(all.end(), added.begin(), added.end());
  admit_sweep(all, limits);
}

}  // namespace wetgran::server
