// Handlers of /v1/studies (docs/api.md, Studies): a study to a target precision of sigma_a, or a bracket of
// F_c (kind critical_force), within a CPU budget. POST stores the study and submits its starting runs; the
// StudyManager plans the rest.
#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "api/study_answers.h"
#include "daemon/clock.h"
#include "studies/critical_study_request.h"
#include "studies/critical_study_runs.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "http/query.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "studies/study_admission.h"
#include "studies/study_request.h"
#include "wetgran/analysis/critical_study_planner.h"
#include "wetgran/analysis/study_planner.h"
#include "wetgran/run/run_cost.h"

namespace wetgran::server {
namespace {

const nlohmann::json& member_or_null(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  return j.contains(key) ? j[key] : kNull;
}

// A number the planner stored, or null.
std::optional<double> stored_number(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

// The fields every study document holds, from its row (`point` and `budget` read from its request).
void fill_head(StudyAnswerHead& a, const StudyRow& s, nlohmann::json point, double budget) {
  a.id = s.id;
  a.state = s.state;
  a.reason = s.reason;
  a.created_at = iso8601(s.created_at);
  a.updated_at = iso8601(s.updated_at);
  a.request = s.request;
  a.point = std::move(point);
  a.budget_cpu_seconds = budget;
  const nlohmann::json& p = s.progress;
  a.decisions = p.contains("decisions") ? p["decisions"] : nlohmann::json::array();
  a.history = p.contains("history") ? p["history"] : nlohmann::json::array();
  a.cpu_spent = p.value("cpu_spent", 0.0);
}

// The runs of a study document: their records, their counts per state.
void add_runs(StudyAnswerHead& a, const std::vector<RunRow>& runs, const RunQueue& queue) {
  std::map<std::string, int> counts;
  for (const auto& st : kRunStateNames.names()) counts[st] = 0;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs) {
    ++counts[std::string(to_string(r.state))];
    list.push_back(run_record_json(r, queue.live(r.id)));
  }
  a.counts = counts;
  a.runs = std::move(list);
}

// A critical-force study's document (docs/api.md, Studies).
nlohmann::json critical_study_json(const StudyRow& s, const std::vector<RunRow>* runs, const RunQueue& queue) {
  const CriticalStudyRequest req = critical_study_request_from_json(s.request);
  const nlohmann::json& p = s.progress;
  CriticalStudyAnswer a;
  fill_head(a, s, req.point, req.budget_cpu_seconds);
  a.target_rel_width = req.target_rel_width;
  const nlohmann::json& estimate = member_or_null(p, "estimate");
  if (!estimate.is_null()) a.estimate = document::read<analysis::CriticalEstimate>(estimate, "progress.estimate");
  if (a.estimate) {
    a.hold = a.estimate->hold;
    if (a.estimate->defined) {
      a.F_c = a.estimate->F_c;
      a.F_c_err = a.estimate->F_c_err;
      a.bracket = CriticalStudyBracket{a.estimate->lo, a.estimate->hi, a.estimate->rel_width};
    }
  }
  a.converged_hold = stored_number(member_or_null(p, "converged_hold"));
  if (p.contains("forces"))
    for (std::size_t i = 0; i < p["forces"].size(); ++i)
      a.forces.push_back(analysis::force_survival_from_json(p["forces"][i], "progress.forces[" + std::to_string(i) + "]"));
  if (runs) {
    a.cpu_spent = trajectory_cpu_seconds(*runs);  // of the finished runs now, which the planner may not have seen yet
    add_runs(a, *runs, queue);
  }
  return document::write(a);
}

// The study's document; with `runs`, its runs (records) and their counts per state.
nlohmann::json study_json(const StudyRow& s, const std::vector<RunRow>* runs, const RunQueue& queue) {
  if (study_kind_of(s.request) == StudyKind::CriticalForce) return critical_study_json(s, runs, queue);
  const StudyRequest req = study_request_from_json(s.request);
  const nlohmann::json& p = s.progress;
  SigmaAStudyAnswer a;
  fill_head(a, s, req.point, req.budget_cpu_seconds);
  a.target_kind = req.target.kind;
  a.target_value = req.target.value;
  const nlohmann::json& estimate = member_or_null(p, "estimate");
  a.estimate = estimate;
  if (estimate.is_object() && estimate.value("defined", false)) {
    a.sigma_a = stored_number(member_or_null(estimate, "sigma_a"));
    a.sigma_a_err = stored_number(member_or_null(estimate, "sigma_a_err"));
  }
  a.target_err = stored_number(member_or_null(p, "target_err"));
  a.projected_cpu_to_target = stored_number(member_or_null(p, "projected_cpu_to_target"));
  if (runs) {
    double spent = 0;
    for (const auto& r : *runs)
      if (r.state != RunState::Cancelled) spent += r.cpu_seconds.value_or(0);
    a.cpu_spent = spent;  // of the finished runs now, which the planner may not have seen yet
    add_runs(a, *runs, queue);
  }
  return document::write(a);
}

}  // namespace

HttpResponse Api::submit_study(const HttpRequest& req) const {
  const nlohmann::json body = parse_json_object(req);
  if (study_kind_of(body) == StudyKind::CriticalForce) return submit_critical_study(body);
  const StudyRequest study = study_request_from_json(body);
  const std::vector<RunSpec> specs = study_starting_runs(study);
  admit_study(study, specs, options_.admission);
  nlohmann::json progress;
  progress["decisions"] = nlohmann::json::array(
      {{{"cpu_seconds", 0.0},
        {"action", "start"},
        {"shear_rates", study.shear_rates},
        {"runs", specs.size()},
        {"reason", "the starting design: " + std::to_string(study.shear_rates.size()) + " shear rates x " +
                       std::to_string(study.seeds_per_rate) + " seeds"}}});
  progress["history"] = nlohmann::json::array();
  const auto [row, runs] = store_.studies().create_study(body, progress, specs, study.priority);
  int created = 0;
  for (const auto& r : runs) created += r.kind != SubmitKind::Existing;
  if (created > 0) queue_.notify();
  Log::info("study " + row.id + " created: " + std::to_string(runs.size()) + " starting runs (" +
            std::to_string(created) + " queued, " + std::to_string(runs.size() - created) + " existing)");
  const std::vector<RunRow> rows = store_.studies().study_runs(row.id);
  auto resp = json_response(202, study_json(row, &rows, queue_));
  resp.set("Location", "/v1/studies/" + row.id);
  return resp;
}

HttpResponse Api::submit_critical_study(const nlohmann::json& body) const {
  const CriticalStudyRequest study = critical_study_request_from_json(body);
  const std::vector<RunSpec> specs = {critical_ramp_spec(study)};
  admit_study_start(study.budget_cpu_seconds, specs, "the range ramp",
                    "a shorter design.ramp_time, a smaller point.L", options_.admission);
  nlohmann::json progress;
  nlohmann::json start = analysis::to_json(analysis::range_ramp_action(
      study.ramp_force_start, study.first_seed, estimate_cost(specs.front()).cpu_seconds));
  start["cpu_seconds"] = 0.0;
  progress["decisions"] = nlohmann::json::array({start});
  progress["history"] = nlohmann::json::array();
  const auto [row, runs] = store_.studies().create_study(body, progress, specs, study.priority);
  if (runs.front().kind != SubmitKind::Existing) queue_.notify();
  Log::info("study " + row.id + " created: a critical-force study");
  const std::vector<RunRow> rows = store_.studies().study_runs(row.id);
  auto resp = json_response(202, study_json(row, &rows, queue_));
  resp.set("Location", "/v1/studies/" + row.id);
  return resp;
}

HttpResponse Api::list_studies(const Query& q) const {
  const int limit = static_cast<int>(q.integer("limit", 1, 1000, "integer [1, 1000]").value_or(100));
  auto rows = store_.studies().list_studies(parse_cursor(q.text("cursor")), limit + 1);
  const bool more = static_cast<int>(rows.size()) > limit;
  if (more) rows.resize(static_cast<std::size_t>(limit));
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : rows) list.push_back(study_json(s, nullptr, queue_));
  nlohmann::json j;
  j["studies"] = std::move(list);
  j["next_cursor"] = more ? nlohmann::json(std::to_string(rows.back().seq)) : nlohmann::json(nullptr);
  return json_response(200, j);
}

HttpResponse Api::get_study(const std::string& id) const {
  auto s = store_.studies().get_study(id);
  if (!s) throw not_found("no study with id '" + id + "'", "id", "the id of an existing study");
  const std::vector<RunRow> runs = store_.studies().study_runs(id);
  return json_response(200, study_json(*s, &runs, queue_));
}

HttpResponse Api::cancel_study(const std::string& id) const {
  auto s = store_.studies().get_study(id);
  if (!s) throw not_found("no study with id '" + id + "'", "id", "the id of an existing study");
  nlohmann::json progress = s->progress;
  if (!progress.contains("decisions") || !progress["decisions"].is_array()) progress["decisions"] = nlohmann::json::array();
  progress["decisions"].push_back({{"cpu_seconds", progress.value("cpu_spent", 0.0)},
                                   {"action", "stop"},
                                   {"state", to_string(StudyState::Cancelled)},
                                   {"reason", "cancelled by a user"}});
  if (!store_.studies().update_study(id, StudyState::Cancelled, "cancelled by a user", progress))
    throw conflict("study " + id + " is " + to_string(store_.studies().get_study(id)->state) + " and cannot be cancelled", "state",
                   to_string(StudyState::Running));
  std::vector<std::string> changed;
  int unchanged = 0, shared = 0;
  for (const auto& r : store_.studies().study_runs(id)) {
    if (r.state != RunState::Queued && r.state != RunState::Running) {
      ++unchanged;
      continue;
    }
    if (store_.studies().run_shared(r.id, id)) {  // another sweep or study still wants it
      ++unchanged;
      ++shared;
      continue;
    }
    const auto out = store_.runs().cancel(r.id);
    if (out.status != Transition::Ok) {
      ++unchanged;
      continue;
    }
    if (out.previous == RunState::Running) queue_.stop_run(r.id);
    changed.push_back(r.id);
  }
  Log::info("study " + id + " cancelled: " + std::to_string(changed.size()) + " runs cancelled, " +
            std::to_string(shared) + " kept for other sweeps or studies");
  return json_response(200, {{"id", id},
                             {"action", "cancel"},
                             {"changed", changed.size()},
                             {"unchanged", unchanged},
                             {"shared", shared},
                             {"runs", changed}});
}

}  // namespace wetgran::server
