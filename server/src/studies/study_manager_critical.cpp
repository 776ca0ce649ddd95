// StudyManager's pass over a critical-force study (docs/api.md, Studies; docs/analysis.md, Critical-force
// studies): its runs read for the planner, the plan's batch turned into runs (extensions with their parents)
// and admitted with the study's runs so far, its progress document (estimate, survival, history, decisions).
#include <nlohmann/json.hpp>

#include "studies/critical_study_request.h"
#include "studies/critical_study_runs.h"
#include "store/ingest.h"
#include "daemon/log.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "studies/study_manager.h"
#include "wetgran/analysis/critical_survival.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/run/run_extension.h"

namespace wetgran::server {

namespace {

// What the planner reads: the study's runs so far, its design, and the cost model's prices of its runs.
analysis::CriticalPlanInput critical_plan_input(const CriticalStudyRequest& req, const CriticalRuns& seen,
                                                double spent) {
  analysis::CriticalPlanInput in;
  in.ramp = seen.ramp;
  in.held = seen.held;
  in.target_rel_width = req.target_rel_width;
  in.seeds = req.seeds;
  in.first_seed = req.first_seed;
  in.hold_time = req.hold_time;
  in.hold_max = critical_hold_max(req);
  in.hold_ramp_time = req.hold_ramp_time;
  in.arrest_window = req.arrest_window;
  in.force_max = req.ramp_force_start;
  in.budget_left = req.budget_cpu_seconds - spent;
  in.ramp_cpu = estimate_cost(critical_ramp_spec(req)).cpu_seconds;
  in.cpu_per_tau = estimate_cost(critical_held_spec(req, req.ramp_force_start / 2, req.first_seed, req.hold_time))
                       .cpu_seconds /
                   (req.hold_ramp_time + req.hold_time);
  return in;
}

// The study's progress document with this pass's estimate, spending and survival curves; the estimate joins
// the history when runs finished since its last entry.
nlohmann::json critical_progress(nlohmann::json progress, const analysis::CriticalPlan& plan, const CriticalRuns& seen,
                                 const std::vector<RunRow>& runs, double spent) {
  progress["estimate"] = analysis::to_json(plan.estimate);
  progress["cpu_spent"] = spent;
  nlohmann::json forces = nlohmann::json::array();
  for (const auto& f : analysis::survival_curves(seen.held)) forces.push_back(analysis::to_json(f));
  progress["forces"] = std::move(forces);
  if (!progress.contains("history") || !progress["history"].is_array()) progress["history"] = nlohmann::json::array();
  if (!progress.contains("decisions") || !progress["decisions"].is_array())
    progress["decisions"] = nlohmann::json::array();
  auto& history = progress["history"];
  int finished = 0;
  for (const auto& r : runs) finished += r.state == RunState::Done || r.state == RunState::Failed;
  if (plan.estimate.defined && (history.empty() || history.back().value("runs", -1) != finished))
    history.push_back({{"cpu_seconds", spent},
                       {"runs", finished},
                       {"lo", plan.estimate.lo},
                       {"hi", plan.estimate.hi},
                       {"rel_width", plan.estimate.rel_width},
                       {"hold", plan.estimate.hold}});
  return progress;
}

// The plan's batch as runs: the ramp and holds from the request, an extension from its parent's parameters
// (parents: the run each extends, or none). `refusal`: why the batch cannot be made (a parent is not in the
// store). Throws ValidationError when a run does not validate.
struct CriticalBatch {
  std::vector<RunSpec> specs;
  std::vector<std::optional<std::string>> parents;
  std::optional<std::string> refusal;
};

CriticalBatch critical_batch(const CriticalStudyRequest& req, const analysis::CriticalPlan& plan, Store& store) {
  CriticalBatch b;
  for (const auto& a : plan.actions) {
    switch (a.kind) {
      case analysis::CriticalActionKind::Ramp:
        b.specs.push_back(critical_ramp_spec(req));
        b.parents.push_back(std::nullopt);
        break;
      case analysis::CriticalActionKind::Hold:
        b.specs.push_back(critical_held_spec(req, a.force, a.seed, a.hold));
        b.parents.push_back(std::nullopt);
        break;
      case analysis::CriticalActionKind::Extend: {
        const auto parent = store.runs().get_run(a.parent);
        if (!parent) {
          b.refusal = "run " + a.parent + " to extend is not in the store";
          return b;
        }
        b.specs.push_back(extended_run(run_spec_from_json(parent->params), req.hold_ramp_time + a.hold));
        b.parents.push_back(a.parent);
        break;
      }
    }
  }
  return b;
}

}  // namespace

std::optional<analysis::CosineDigest> StudyManager::cosine_digest_of(const std::string& run_id) {
  if (auto it = cosine_digests_.find(run_id); it != cosine_digests_.end()) return it->second;
  std::optional<analysis::CosineDigest> d;
  if (auto blob = store_.blobs().result(run_id)) {
    try {
      d = analysis::cosine_digest_from_result(nlohmann::json::parse(blob_text(*blob)), run_id);
    } catch (const std::exception& e) {
      Log::warn("run " + run_id + ": no digest for its study: " + e.what());
    }
  }
  return cosine_digests_[run_id] = d;
}

void StudyManager::plan_critical(const StudyRow& row) {
  const std::string& id = row.id;
  const CriticalStudyRequest req = critical_study_request_from_json(row.request);
  const auto runs = store_.studies().study_runs(id);
  const CriticalRuns seen =
      critical_runs(req, runs, [&](const std::string& run_id) { return cosine_digest_of(run_id); });
  const double spent = trajectory_cpu_seconds(runs);
  const analysis::CriticalPlan plan = analysis::plan_critical_study(critical_plan_input(req, seen, spent));
  if (plan.verdict == analysis::CriticalVerdict::Running && plan.actions.empty()) return;  // waits for its runs

  nlohmann::json progress = critical_progress(row.progress, plan, seen, runs, spent);
  if (plan.verdict != analysis::CriticalVerdict::Running) {
    if (plan.verdict == analysis::CriticalVerdict::Met) progress["converged_hold"] = plan.estimate.hold;
    return end_study(id, study_state(plan.verdict), plan.reason, spent, progress);
  }

  CriticalBatch batch;
  try {
    batch = critical_batch(req, plan, store_);
  } catch (const ValidationError& e) {
    return end_study(id, StudyState::OutOfReach, "a run of the study does not validate: " + std::string(e.what()),
                     spent, progress);
  }
  if (batch.refusal) return end_study(id, StudyState::OutOfReach, *batch.refusal, spent, progress);
  if (auto refused = batch_refusal(runs, batch.specs))
    return end_study(id, StudyState::OutOfReach, *refused, spent, progress);
  for (const auto& a : plan.actions) {
    nlohmann::json d = analysis::to_json(a);
    d["cpu_seconds"] = spent;
    progress["decisions"].push_back(std::move(d));
  }
  if (store_.studies().add_study_runs(id, batch.specs, req.priority, progress, batch.parents)) {
    Log::info("study " + id + ": " + std::to_string(batch.specs.size()) + " more runs (" + plan.reason + ")");
    queue_.notify();
  }
}

}  // namespace wetgran::server
