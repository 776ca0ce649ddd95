// The planner of a study to a target precision (docs/analysis.md, Studies): from the runs a study has at
// each shear rate, the estimate of sigma_a with its error bar, whether the study is finished (and why),
// and otherwise the next runs: chosen by the drop of var(sigma_a) they are predicted to buy per CPU second
// (the planned strategy), or one more seed per rate in turn (the uniform strategy, the comparison).
// Pure code: no store, no server. Units: wetgran/units.h (stress F_c/D, shear rate 1/tau, CPU time s).
//
// The estimate: sigma = a + b shear_rate^2 fitted (fit_quadratic) to the rate means m_i of n_i runs each,
// with var(m_i) = s2 m_i^2 / n_i where s2 is the within-rate relative variance pooled over every rate,
//   s2 = sum_i sum_j (x_ij / m_i - 1)^2 / nu,   nu = sum_i (n_i - 1),
// so that a rate with 1 or 2 runs still has a sound weight. sigma_a = a; sigma_a_err = t_nu * sqrt(var(a)),
// with t_nu the Student-t factor of one standard deviation's coverage (68.27 %) at the pooled nu. The
// quadratic law is tested by F = chi2 / (k - 2) against the F(k - 2, nu) distribution (k: rates in the fit).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wetgran::analysis {

// Every rate in the fit needs this many runs with values before the study can be met.
inline constexpr int kStudyMinRunsPerRate = 3;
// The quadratic law is rejected when the F test's p-value is below this.
inline constexpr double kStudyModelPValue = 0.01;
// The coverage of the error bar: one standard deviation of a normal distribution.
inline constexpr double kStudyErrorCoverage = 0.682689492137;
// A new shear rate below the lowest one is the lowest divided by this.
inline constexpr double kStudyLowerRateFactor = 2.0;

// What a study's runs at one shear rate gave.
struct StudyRate {
  double shear_rate = 0;
  std::vector<double> values;       // each run's filtered sigma_xy mean, for runs with accepted snapshots (F_c/D)
  std::vector<double> cpu_seconds;  // every finished run at this rate, with or without a value (s)
  int pending = 0;                  // runs submitted and not finished yet (in flight)
};

enum class StudyTargetKind { Relative, Absolute };
struct StudyTarget {
  StudyTargetKind kind = StudyTargetKind::Relative;
  double value = 0.02;  // relative: of |sigma_a|; absolute: F_c/D
  // The target as an absolute error at the estimate sigma_a.
  double absolute(double sigma_a) const;
};

// How a study adds runs once it has an estimate. Both share the estimate and the stopping rules.
//   Planned: the best drop of var(sigma_a) per CPU second among one more seed at a rate of the fit and a
//            new rate (below the lowest, or between two neighbours).
//   Uniform: one more seed per rate, round-robin over the rates the study has (the rate with the fewest
//            finished runs first, the lowest rate among equals); never a new rate.
enum class StudyStrategy { Planned, Uniform };
const char* to_string(StudyStrategy s);  // "planned", "uniform"
std::optional<StudyStrategy> study_strategy_from_string(std::string_view s);

struct StudyPlanInput {
  std::vector<StudyRate> rates;   // any order; rates without finished runs are ignored
  StudyTarget target;
  StudyStrategy strategy = StudyStrategy::Planned;
  double budget_left = 0;         // CPU seconds the study may still spend, runs in flight not deducted
  int batch = 1;                  // runs to propose at most (the free workers)
  double shear_rate_min = 0;      // new rates stay above this (exclusive) and ...
  double shear_rate_max = 10;     // ... at or below this (the run-parameter table's range)
};

// The fit of the current runs.
struct StudyEstimate {
  bool defined = false;
  std::string note;             // why it is not defined
  double sigma_a = 0;           // F_c/D
  double sigma_a_se = 0;        // sqrt(var(a)) with the pooled variance (F_c/D)
  double sigma_a_err = 0;       // t_nu * sigma_a_se: the error bar (F_c/D)
  double t_factor = 0;
  int pooled_dof = 0;           // nu
  double relative_variance = 0; // s2
  double b = 0;                 // F_c/D tau^2
  double chi2 = 0;
  int fit_dof = 0;              // k - 2
  std::optional<double> p_value;  // of the F test; none when fit_dof = 0
  std::vector<double> fitted_rates;
};

enum class StudyActionKind { Seed, NewRate };
const char* to_string(StudyActionKind k);

struct StudyAction {
  StudyActionKind kind = StudyActionKind::Seed;
  double shear_rate = 0;
  int runs = 1;                 // runs to submit at that rate
  double expected_cpu = 0;      // s, for all of them
  double predicted_err = 0;     // sigma_a_err after the action (F_c/D), at the current pooled variance
  double score = 0;             // drop of var(a) per CPU second ((F_c/D)^2 / s)
  std::string reason;
};

// How a study stands after a plan; the server's study state (server/src/studies/study_state.h) names each.
enum class StudyVerdict { Running, Met, BudgetSpent, OutOfReach, ModelRejected };

struct StudyPlan {
  StudyEstimate estimate;
  StudyVerdict verdict = StudyVerdict::Running;
  std::string reason;                             // why that verdict
  std::vector<StudyAction> actions;               // when running: the next batch, best first
  std::optional<double> projected_cpu_to_target;  // more CPU seconds to reach the target at this design
};

// The fit alone.
StudyEstimate estimate_sigma_a(const std::vector<StudyRate>& rates);
// How estimate_sigma_a's error is made, and why GET /v1/fits on the same runs differs (a study's
// sigma_a_method; the fit's own sentence is Fit::sigma_a_method).
inline constexpr const char* kStudySigmaAMethod =
    "sigma_a_err is Student's t (68.27 %, pooled degrees of freedom) times the standard error of the intercept "
    "fitted with the within-rate relative variance pooled over all rates; GET /v1/fits weights each rate by its "
    "own standard error without a t factor, so on the same runs the two differ";

// With runs in flight (pending), the next runs are planned alongside them only when every rate with runs or
// runs in flight has kStudyMinRunsPerRate finished ones (so the estimate never rests on a rate's first runs);
// the runs in flight count in the design as runs at the rate mean and their expected CPU (the rate's mean)
// is deducted from the budget left; and the verdict stays Running (with no actions when none are to be added)
// until they are finished.
// Throws std::invalid_argument for a non-positive target, batch < 1, a rate given twice or pending < 0.
StudyPlan plan_study(const StudyPlanInput& input);

}  // namespace wetgran::analysis
