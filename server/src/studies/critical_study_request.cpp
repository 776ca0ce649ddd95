#include "studies/critical_study_request.h"

#include <cmath>

#include "api/api_support.h"
#include "http/problem.h"
#include "studies/study_fields.h"
#include "studies/study_request.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

// A positive value of a run parameter (its table range, and above 0), named as the study names it.
double positive_parameter(const nlohmann::json& v, const char* parameter, const std::string& field) {
  const auto& p = run_parameter(parameter);
  const std::string allowed = p.allowed() + " and > 0";
  if (!v.is_number() || !(v.get<double>() > 0)) throw unprocessable(field + " must be a number > 0", field, allowed);
  try {
    return p.read(v).get<double>();
  } catch (const ValidationError& e) {
    throw ValidationError(field, e.detail(), allowed);
  }
}

RunSpec spec_of(const CriticalStudyRequest& study, nlohmann::json own) {
  nlohmann::json j = study.point;
  for (auto& [k, v] : own.items()) j[k] = v;
  j["protocol"] = "cosine";
  try {
    return run_spec_from_json(j);
  } catch (const ValidationError& e) {
    const bool from_point = study.point.contains(e.field());
    throw ValidationError(from_point ? "point." + e.field() : e.field(), e.detail(), e.allowed());
  }
}

// The study's point: the cosine protocol's parameters but the forces, times and seed, which the design
// chooses.
nlohmann::json critical_point(const nlohmann::json& body) {
  nlohmann::json point = study_object_member(body, "point", true);
  if (auto p = point.find("protocol"); p != point.end() && *p != "cosine")
    throw bad_request("a critical-force study runs the cosine protocol only, not " + p->dump(), "point.protocol",
                      "\"cosine\"");
  for (const char* own : {"seed", "force_amplitude", "force_start", "ramp_time", "time", "time_skip"})
    if (point.contains(own))
      throw unprocessable(std::string("point.") + own + ": the study chooses the forces, times and seeds (design)",
                          std::string("point.") + own,
                          "absent; see design.ramp_force_start, design.ramp_time, design.hold_time, "
                          "design.hold_ramp_time, design.seeds, design.first_seed");
  point.erase("protocol");
  return point;
}

// The design's members into `s` (absent ones keep their defaults).
void read_critical_design(const nlohmann::json& body, CriticalStudyRequest& s) {
  const nlohmann::json& design = study_object_member(body, "design", false);
  refuse_unknown_members(design, "design.",
                         {"seeds", "first_seed", "ramp_force_start", "ramp_time", "hold_time", "hold_ramp_time"});
  if (auto it = design.find("seeds"); it != design.end())
    s.seeds = study_int_in(*it, "design.seeds", kCriticalSeedsMin, kCriticalSeedsMax);
  if (auto it = design.find("first_seed"); it != design.end())
    s.first_seed = study_unsigned_in(*it, "design.first_seed", kStudyFirstSeedMax);
  if (auto it = design.find("ramp_force_start"); it != design.end())
    s.ramp_force_start = positive_parameter(*it, "force_start", "design.ramp_force_start");
  if (auto it = design.find("ramp_time"); it != design.end())
    s.ramp_time = positive_parameter(*it, "ramp_time", "design.ramp_time");
  if (auto it = design.find("hold_time"); it != design.end())
    s.hold_time = positive_parameter(*it, "time", "design.hold_time");
  if (auto it = design.find("hold_ramp_time"); it != design.end())
    s.hold_ramp_time = positive_parameter(*it, "ramp_time", "design.hold_ramp_time");
}

}  // namespace

CriticalStudyRequest critical_study_request_from_json(const nlohmann::json& body) {
  refuse_unknown_members(body, "", {"kind", "point", "target", "budget", "design", "priority"});
  CriticalStudyRequest s;
  s.point = critical_point(body);

  const nlohmann::json& target = study_object_member(body, "target", false);
  refuse_unknown_members(target, "target.", {"bracket_rel_width"});
  if (auto it = target.find("bracket_rel_width"); it != target.end())
    s.target_rel_width = study_number_in(*it, "target.bracket_rel_width", kCriticalWidthRange);

  s.budget_cpu_seconds = study_budget(body, kStudyBudgetRange);
  read_critical_design(body, s);
  if (auto it = body.find("priority"); it != body.end()) {
    nlohmann::json p = {{"priority", *it}};
    s.priority = take_priority(p);
  }

  // The point's fields, checked once with a real held run; then what the holds need of them.
  const RunSpec first = critical_held_spec(s, s.ramp_force_start / 2, s.first_seed, s.hold_time);
  s.arrest_window = first.arrest_window;
  s.snapshots = first.snapshots;
  if (!(s.hold_time > s.arrest_window))
    throw unprocessable("design.hold_time = " + format_number(s.hold_time) + " is not longer than the arrest window " +
                            format_number(s.arrest_window) + " tau: no held run could arrest",
                        "design.hold_time", "(" + format_number(s.arrest_window) + ", " +
                                                format_number(critical_hold_max(s)) + "] tau (above point.arrest_window)");
  if (!(s.ramp_time > s.arrest_window))
    throw unprocessable("design.ramp_time = " + format_number(s.ramp_time) + " is not longer than the arrest window " +
                            format_number(s.arrest_window) + " tau: the range ramp could not arrest",
                        "design.ramp_time", "above point.arrest_window (" + format_number(s.arrest_window) + " tau)");
  if (first.snapshots < 2)
    throw unprocessable("point.snapshots = 1 leaves a held run no snapshot spacing to extend it by", "point.snapshots",
                        "integer [2, " + format_number(run_parameter("snapshots").range.hi) + "]");
  critical_ramp_spec(s);
  return s;
}

RunSpec critical_ramp_spec(const CriticalStudyRequest& study) {
  return spec_of(study, {{"seed", study.first_seed},
                         {"force_start", study.ramp_force_start},
                         {"force_amplitude", 0.0},
                         {"ramp_time", study.ramp_time},
                         {"time", study.ramp_time},
                         {"time_skip", 0.0}});
}

RunSpec critical_held_spec(const CriticalStudyRequest& study, double force, std::uint64_t seed, double hold) {
  nlohmann::json own = {{"seed", seed},
                        {"force_start", study.ramp_force_start},
                        {"force_amplitude", force},
                        {"ramp_time", study.hold_ramp_time},
                        {"time", study.hold_ramp_time + hold},
                        {"time_skip", study.hold_ramp_time}};
  if (study.snapshots > 0) {
    const double spacings = std::round((study.snapshots - 1) * hold / study.hold_time);
    own["snapshots"] = static_cast<long long>(spacings) + 1;
  }
  return spec_of(study, std::move(own));
}

double critical_hold_max(const CriticalStudyRequest& study) {
  return run_parameter("time").range.hi - study.hold_ramp_time;
}

}  // namespace wetgran::server
