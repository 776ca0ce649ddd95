// Handlers of /v1/studies (docs/api.md, Studies): a study to a target precision of sigma_a, or a bracket of
// F_c (kind critical_force), within a CPU budget. POST stores the study and submits its starting runs; the
// StudyManager plans the rest.
#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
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

nlohmann::json target_json(const StudyRequest& s) {
  return {{"kind", s.target.kind == analysis::StudyTargetKind::Relative ? "sigma_a_rel_err" : "sigma_a_abs_err"},
          {"value", s.target.value}};
}

nlohmann::json member_or_null(const nlohmann::json& j, const char* key) {
  return j.contains(key) ? j[key] : nlohmann::json(nullptr);
}

// The runs of a study document: their records, their counts per state.
void add_runs(nlohmann::json& j, const std::vector<RunRow>& runs, const RunQueue& queue) {
  std::map<std::string, int> counts;
  for (const auto& st : kRunStateNames.names()) counts[st] = 0;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs) {
    ++counts[std::string(to_string(r.state))];
    list.push_back(run_record_json(r, queue.live(r.id)));
  }
  j["counts"] = counts;
  j["runs"] = std::move(list);
}

// The common head of a study document.
nlohmann::json study_head(const StudyRow& s, const char* kind) {
  nlohmann::json j;
  j["id"] = s.id;
  j["kind"] = kind;
  j["state"] = to_string(s.state);
  j["reason"] = s.reason;
  j["created_at"] = iso8601(s.created_at);
  j["updated_at"] = iso8601(s.updated_at);
  j["request"] = s.request;
  const nlohmann::json& p = s.progress;
  j["decisions"] = p.contains("decisions") ? p["decisions"] : nlohmann::json::array();
  j["history"] = p.contains("history") ? p["history"] : nlohmann::json::array();
  j["cpu_spent"] = p.value("cpu_spent", 0.0);
  return j;
}

// A critical-force study's document (docs/api.md, Studies).
nlohmann::json critical_study_json(const StudyRow& s, const std::vector<RunRow>* runs, const RunQueue& queue) {
  const CriticalStudyRequest req = critical_study_request_from_json(s.request);
  const nlohmann::json& p = s.progress;
  const nlohmann::json estimate = member_or_null(p, "estimate");
  const bool defined = estimate.is_object() && estimate.value("defined", false);
  nlohmann::json j = study_head(s, kStudyKindCriticalForce);
  j["point"] = req.point;
  j["target"] = {{"bracket_rel_width", req.target_rel_width}};
  j["budget_cpu_seconds"] = req.budget_cpu_seconds;
  j["F_c"] = defined ? estimate["F_c"] : nlohmann::json(nullptr);
  j["F_c_err"] = defined ? estimate["F_c_err"] : nlohmann::json(nullptr);
  j["bracket"] = defined ? nlohmann::json{{"lo", estimate["lo"]}, {"hi", estimate["hi"]},
                                          {"rel_width", estimate["rel_width"]}}
                         : nlohmann::json(nullptr);
  j["hold"] = estimate.is_object() ? estimate.value("hold", nlohmann::json(nullptr)) : nlohmann::json(nullptr);
  j["converged_hold"] = member_or_null(p, "converged_hold");
  j["estimate"] = estimate;
  j["forces"] = p.contains("forces") ? p["forces"] : nlohmann::json::array();
  if (runs) {
    j["cpu_spent"] = trajectory_cpu_seconds(*runs);  // of the finished runs now, which the planner may not have seen yet
    add_runs(j, *runs, queue);
  }
  return j;
}

// The study's document; with `runs`, its runs (records) and their counts per state.
nlohmann::json study_json(const StudyRow& s, const std::vector<RunRow>* runs, const RunQueue& queue) {
  if (study_kind_of(s.request) == StudyKind::CriticalForce) return critical_study_json(s, runs, queue);
  const StudyRequest req = study_request_from_json(s.request);
  const nlohmann::json& p = s.progress;
  const nlohmann::json estimate = member_or_null(p, "estimate");
  const bool defined = estimate.is_object() && estimate.value("defined", false);
  nlohmann::json j = study_head(s, kStudyKindSigmaA);
  j["point"] = req.point;
  j["target"] = target_json(req);
  j["budget_cpu_seconds"] = req.budget_cpu_seconds;
  j["sigma_a"] = defined ? estimate["sigma_a"] : nlohmann::json(nullptr);
  j["sigma_a_err"] = defined ? estimate["sigma_a_err"] : nlohmann::json(nullptr);
  j["sigma_a_method"] = analysis::kStudySigmaAMethod;
  j["target_err"] = member_or_null(p, "target_err");
  j["estimate"] = estimate;
  j["projected_cpu_to_target"] = member_or_null(p, "projected_cpu_to_target");
  if (runs) {
    double spent = 0;
    for (const auto& r : *runs)
      if (r.state != RunState::Cancelled) spent += r.cpu_seconds.value_or(0);
    j["cpu_spent"] = spent;  // of the finished runs now, which the planner may not have seen yet
    add_runs(j, *runs, queue);
  }
  return j;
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
  const auto [row, runs] = store_.create_study(body, progress, specs, study.priority);
  int created = 0;
  for (const auto& r : runs) created += r.kind != SubmitKind::Existing;
  if (created > 0) queue_.notify();
  Log::info("study " + row.id + " created: " + std::to_string(runs.size()) + " starting runs (" +
            std::to_string(created) + " queued, " + std::to_string(runs.size() - created) + " existing)");
  const std::vector<RunRow> rows = store_.study_runs(row.id);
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
  const auto [row, runs] = store_.create_study(body, progress, specs, study.priority);
  if (runs.front().kind != SubmitKind::Existing) queue_.notify();
  Log::info("study " + row.id + " created: a critical-force study");
  const std::vector<RunRow> rows = store_.study_runs(row.id);
  auto resp = json_response(202, study_json(row, &rows, queue_));
  resp.set("Location", "/v1/studies/" + row.id);
  return resp;
}

HttpResponse Api::list_studies(const Query& q) const {
  const int limit = static_cast<int>(q.integer("limit", 1, 1000, "integer [1, 1000]").value_or(100));
  auto rows = store_.list_studies(parse_cursor(q.text("cursor")), limit + 1);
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
  auto s = store_.get_study(id);
  if (!s) throw not_found("no study with id '" + id + "'", "id", "the id of an existing study");
  const std::vector<RunRow> runs = store_.study_runs(id);
  return json_response(200, study_json(*s, &runs, queue_));
}

HttpResponse Api::cancel_study(const std::string& id) const {
  auto s = store_.get_study(id);
  if (!s) throw not_found("no study with id '" + id + "'", "id", "the id of an existing study");
  nlohmann::json progress = s->progress;
  if (!progress.contains("decisions") || !progress["decisions"].is_array()) progress["decisions"] = nlohmann::json::array();
  progress["decisions"].push_back({{"cpu_seconds", progress.value("cpu_spent", 0.0)},
                                   {"action", "stop"},
                                   {"state", to_string(StudyState::Cancelled)},
                                   {"reason", "cancelled by a user"}});
  if (!store_.update_study(id, StudyState::Cancelled, "cancelled by a user", progress))
    throw conflict("study " + id + " is " + to_string(store_.get_study(id)->state) + " and cannot be cancelled", "state",
                   to_string(StudyState::Running));
  std::vector<std::string> changed;
  int unchanged = 0, shared = 0;
  for (const auto& r : store_.study_runs(id)) {
    if (r.state != RunState::Queued && r.state != RunState::Running) {
      ++unchanged;
      continue;
    }
    if (store_.run_shared(r.id, id)) {  // another sweep or study still wants it
      ++unchanged;
      ++shared;
      continue;
    }
    const auto out = store_.cancel(r.id);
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
