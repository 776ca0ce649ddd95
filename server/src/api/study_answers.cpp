#include "api/study_answers.h"

#include "api/json_valued_field.h"
#include "studies/study_request.h"
#include "wetgran/units.h"

namespace wetgran::server {
namespace {

using document::field;
using document::Field;
using document::Json;
using document::Null;

inline constexpr auto kStudyTargetNames = enum_names<analysis::StudyTargetKind>(
    "study target", {{analysis::StudyTargetKind::Relative, "sigma_a_rel_err"},
                     {analysis::StudyTargetKind::Absolute, "sigma_a_abs_err"}});

// A member of the head as a member of the answer T (for the builders, which take T's members).
template <class T, class M>
M T::*of(M StudyAnswerHead::*member) {
  return member;
}

Json ref(const std::string& component) { return {{"$ref", "#/components/schemas/" + component}}; }

Json array_of(Json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

// The fields every study document opens with (its kind, the schema of its planner's decisions and of its
// history's entries given) and the fields of its runs, which close it.
template <class T>
std::vector<Field<T>> head_fields(const char* kind, Json decision, Json history_entry) {
  return {field<T, std::string>("id", of<T>(&StudyAnswerHead::id), "", "the study's id"),
          document::constant<T>("kind", kind, "the study's kind"),
          document::named<T>("state", of<T>(&StudyAnswerHead::state), kStudyStateNames,
                             "running, or how the study ended"),
          field<T, std::string>("reason", of<T>(&StudyAnswerHead::reason), "", "why the study ended (empty while running)"),
          field<T, std::string>("created_at", of<T>(&StudyAnswerHead::created_at), "", "ISO 8601 UTC"),
          field<T, std::string>("updated_at", of<T>(&StudyAnswerHead::updated_at), "", "ISO 8601 UTC"),
          json_valued<T>("request", of<T>(&StudyAnswerHead::request), {{"type", "object"}}, "the request as posted"),
          json_valued<T>("point", of<T>(&StudyAnswerHead::point), {{"type", "object"}},
                         "the point's run parameters besides the study's own"),
          field<T, double>("budget_cpu_seconds", of<T>(&StudyAnswerHead::budget_cpu_seconds), units::kCpuTimeUnit,
                           "the CPU time the study may spend"),
          json_valued<T>("decisions", of<T>(&StudyAnswerHead::decisions), array_of(std::move(decision)),
                         "the planner's decisions in order, each at the CPU seconds spent when it was taken"),
          json_valued<T>("history", of<T>(&StudyAnswerHead::history), array_of(std::move(history_entry)),
                         "the estimate after each plan with more finished runs"),
          field<T, double>("cpu_spent", of<T>(&StudyAnswerHead::cpu_spent), units::kCpuTimeUnit,
                           "CPU time of the study's finished runs")};
}

template <class T>
std::vector<Field<T>> runs_fields() {
  return {json_valued<T>("counts", of<T>(&StudyAnswerHead::counts),
                         {{"type", "object"}, {"additionalProperties", {{"type", "integer"}}}},
                         "the study's runs per state (GET /v1/studies/{id} and POST only)"),
          json_valued<T>("runs", of<T>(&StudyAnswerHead::runs), array_of(ref("RunRecord")),
                         "the study's runs (GET /v1/studies/{id} and POST only)")};
}

template <class T>
std::vector<Field<T>> joined(std::vector<Field<T>> a, std::vector<Field<T>> b, std::vector<Field<T>> c) {
  for (auto& f : b) a.push_back(std::move(f));
  for (auto& f : c) a.push_back(std::move(f));
  return a;
}

Json number() { return {{"type", "number"}}; }
Json nullable_number() { return {{"type", Json::array({"number", "null"})}}; }

Json object(Json properties, Json required) {
  return {{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}

// A sigma_a study's decisions (study_manager.cpp) and history entries.
Json sigma_a_decision() {
  return object({{"cpu_seconds", number()},
                 {"action", document::detail::words_schema({"start", "seed", "new_rate", "stop"})},
                 {"shear_rate", number()},
                 {"shear_rates", array_of(number())},
                 {"runs", {{"type", "integer"}}},
                 {"expected_cpu", nullable_number()},
                 {"predicted_err", nullable_number()},
                 {"state", {{"type", "string"}}},
                 {"reason", {{"type", "string"}}}},
                {"cpu_seconds", "action", "reason"});
}

Json sigma_a_history_entry() {
  return object({{"cpu_seconds", number()}, {"runs", {{"type", "integer"}}}, {"sigma_a", nullable_number()},
                 {"err", nullable_number()}},
                {"cpu_seconds", "runs", "sigma_a", "err"});
}

// A critical-force study's decisions: a CriticalAction at the CPU seconds spent, or the stop with the state.
Json critical_decision() {
  Json stop = object({{"action", {{"const", "stop"}}}, {"state", {{"type", "string"}}}, {"reason", {{"type", "string"}}}},
                     {"action", "state", "reason"});
  Json d = object({{"cpu_seconds", number()}}, {"cpu_seconds"});
  d["anyOf"] = Json::array({ref("CriticalAction"), std::move(stop)});
  return d;
}

Json critical_history_entry() {
  return object({{"cpu_seconds", number()},
                 {"runs", {{"type", "integer"}}},
                 {"lo", number()},
                 {"hi", number()},
                 {"rel_width", number()},
                 {"hold", number()}},
                Json::array());
}

}  // namespace

const document::Table<SigmaAStudyAnswer>& document_table(document::Tag<SigmaAStudyAnswer>) {
  using S = SigmaAStudyAnswer;
  static const document::Table<S> t{
      "Study",
      "docs/api.md, Studies: a sigma_a study",
      joined<S>(head_fields<S>(kStudyKindSigmaA, sigma_a_decision(), sigma_a_history_entry()),
                {document::group<S>("target", "the target error",
                                    {document::named("kind", &S::target_kind, kStudyTargetNames,
                                                     "sigma_a_rel_err: relative; sigma_a_abs_err: absolute"),
                                     field("value", &S::target_value, "", "the error to reach")}),
                 field("sigma_a", &S::sigma_a, units::kStressUnit, "the estimate's sigma_a (null until defined)"),
                 field("sigma_a_err", &S::sigma_a_err, units::kStressUnit,
                       "the estimate's error of sigma_a (null until defined)"),
                 document::constant<S>("sigma_a_method", analysis::kStudySigmaAMethod,
                                       "how sigma_a_err is made, and why GET /v1/fits on the same runs differs"),
                 field("target_err", &S::target_err, units::kStressUnit,
                       "the target as an absolute error at sigma_a now"),
                 json_valued<S>("estimate", &S::estimate, {{"type", Json::array({"object", "null"})}},
                                "the planner's fit: sigma_a, sigma_a_err, sigma_a_se, t_factor, pooled_dof, "
                                "relative_variance, b, chi2, fit_dof, p_value, fitted_rates; or defined false and a "
                                "note"),
                 field("projected_cpu_to_target", &S::projected_cpu_to_target, units::kCpuTimeUnit,
                       "the planner's projection of the CPU time to the target")},
                runs_fields<S>())};
  return t;
}

const document::Table<CriticalStudyBracket>& document_table(document::Tag<CriticalStudyBracket>) {
  using B = CriticalStudyBracket;
  static const document::Table<B> t{
      "",
      "the bracket of F_c",
      {field("lo", &B::lo, units::kForceUnit, "the highest known arrested force below hi", Null::Allowed),
       field("hi", &B::hi, units::kForceUnit, "the lowest known flowing force", Null::Allowed),
       field("rel_width", &B::rel_width, "", "(hi - lo) / ((hi + lo) / 2)", Null::Allowed)}};
  return t;
}

const document::Table<CriticalStudyAnswer>& document_table(document::Tag<CriticalStudyAnswer>) {
  using C = CriticalStudyAnswer;
  static const document::Table<C> t{
      "CriticalForceStudy",
      "docs/api.md, Studies: a critical-force study",
      joined<C>(head_fields<C>(kStudyKindCriticalForce, critical_decision(), critical_history_entry()),
                {document::group<C>("target", "the target width",
                                    {field("bracket_rel_width", &C::target_rel_width, "",
                                           "(hi - lo) / ((hi + lo) / 2) to reach")}),
                 field("F_c", &C::F_c, units::kForceUnit, "the bracket's midpoint (null until there is a bracket)"),
                 field("F_c_err", &C::F_c_err, units::kForceUnit, "the estimate's error of F_c (null until there is "
                                                                    "a bracket)"),
                 field("bracket", &C::bracket, "", "the estimate's bracket (null until there is one)", Null::Allowed),
                 field("hold", &C::hold, units::kTimeUnit, "the hold the bracket is read at"),
                 field("converged_hold", &C::converged_hold, units::kTimeUnit, "the hold at which the study was met"),
                 field("estimate", &C::estimate, "", "the planner's estimate (null before its first plan)",
                       Null::Allowed),
                 field("forces", &C::forces, "", "survival of the flow under each held force, ascending")},
                runs_fields<C>())};
  return t;
}

}  // namespace wetgran::server
