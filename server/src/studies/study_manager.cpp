#include "studies/study_manager.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <nlohmann/json.hpp>

#include "store/ingest.h"
#include "daemon/log.h"
#include "exec/run_queue.h"
#include "http/problem.h"
#include "store/store.h"
#include "studies/study_admission.h"
#include "studies/study_request.h"
#include "wetgran/analysis/study_planner.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json estimate_json(const analysis::StudyEstimate& e) {
  nlohmann::json j;
  j["defined"] = e.defined;
  if (!e.defined) {
    j["note"] = e.note;
    return j;
  }
  j["sigma_a"] = number_or_null(e.sigma_a);
  j["sigma_a_err"] = number_or_null(e.sigma_a_err);
  j["sigma_a_se"] = number_or_null(e.sigma_a_se);
  j["t_factor"] = number_or_null(e.t_factor);
  j["pooled_dof"] = e.pooled_dof;
  j["relative_variance"] = number_or_null(e.relative_variance);
  j["b"] = number_or_null(e.b);
  j["chi2"] = number_or_null(e.chi2);
  j["fit_dof"] = e.fit_dof;
  j["p_value"] = e.p_value ? number_or_null(*e.p_value) : nlohmann::json(nullptr);
  j["fitted_rates"] = e.fitted_rates;
  return j;
}

nlohmann::json& array_member(nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array()) j[key] = nlohmann::json::array();
  return j[key];
}

// A sigma_a study's runs by shear rate: the finished runs' values and CPU times, the runs in flight, and each
// rate's next seed (after its highest, from the first seed).
struct StudyRunTally {
  std::map<double, analysis::StudyRate> by_rate;
  std::map<double, std::uint64_t> next_seed;
  double spent = 0;
  int finished = 0, running = 0;
};

// nullopt while a run of the study waits for a worker: none is free for more.
std::optional<StudyRunTally> tally_runs(
    const StudyRequest& req, const std::vector<RunRow>& runs,
    const std::function<std::optional<analysis::RunDigest>(const std::string&)>& digest_of) {
  StudyRunTally t;
  for (const auto& r : runs) {
    if (r.state == RunState::Queued) return std::nullopt;
    const double rate = r.params.at("shear_rate").get<double>();
    auto& next = t.next_seed.try_emplace(rate, req.first_seed).first->second;
    next = std::max(next, r.params.at("seed").get<std::uint64_t>() + 1);
    if (r.state == RunState::Cancelled) continue;
    auto& at = t.by_rate[rate];
    at.shear_rate = rate;
    if (r.state == RunState::Running) {
      ++at.pending;
      ++t.running;
      continue;
    }
    const double cpu = r.cpu_seconds.value_or(0);
    t.spent += cpu;
    ++t.finished;
    at.cpu_seconds.push_back(cpu);
    if (r.state != RunState::Done) continue;
    const auto d = digest_of(r.id);
    if (d && d->ok() && d->accepted > 0) at.values.push_back(d->mean_xy);
  }
  return t;
}

// The study's progress document with this pass's estimate, spending and projection; the estimate joins the
// history when runs finished since its last entry.
nlohmann::json sigma_a_progress(nlohmann::json progress, const StudyRequest& req, const analysis::StudyPlan& plan,
                                const StudyRunTally& t) {
  progress["estimate"] = estimate_json(plan.estimate);
  progress["cpu_spent"] = t.spent;
  progress["target_err"] = plan.estimate.defined ? number_or_null(req.target.absolute(plan.estimate.sigma_a))
                                                 : nlohmann::json(nullptr);
  progress["projected_cpu_to_target"] =
      plan.projected_cpu_to_target ? number_or_null(*plan.projected_cpu_to_target) : nlohmann::json(nullptr);
  auto& history = array_member(progress, "history");
  if (plan.estimate.defined && (history.empty() || history.back().value("runs", -1) != t.finished))
    history.push_back({{"cpu_seconds", t.spent},
                       {"runs", t.finished},
                       {"sigma_a", number_or_null(plan.estimate.sigma_a)},
                       {"err", number_or_null(plan.estimate.sigma_a_err)}});
  array_member(progress, "decisions");
  return progress;
}

// The plan's batch as runs, each rate's seeds counted on from `next_seed`, and its decisions, recorded once
// the batch is admitted. Throws ValidationError when a run does not validate.
struct SigmaABatch {
  std::vector<RunSpec> specs;
  nlohmann::json decisions = nlohmann::json::array();
};

SigmaABatch sigma_a_batch(const StudyRequest& req, const analysis::StudyPlan& plan,
                          std::map<double, std::uint64_t>& next_seed, double spent) {
  SigmaABatch b;
  for (const auto& a : plan.actions) {
    std::uint64_t& seed = next_seed.try_emplace(a.shear_rate, req.first_seed).first->second;
    for (int k = 0; k < a.runs; ++k) b.specs.push_back(study_run_spec(req, a.shear_rate, seed++));
    b.decisions.push_back({{"cpu_seconds", spent},
                           {"action", analysis::to_string(a.kind)},
                           {"shear_rate", a.shear_rate},
                           {"runs", a.runs},
                           {"expected_cpu", number_or_null(a.expected_cpu)},
                           {"predicted_err", number_or_null(a.predicted_err)},
                           {"reason", a.reason}});
  }
  return b;
}

}  // namespace

StudyManager::StudyManager(Store& store, RunQueue& queue, AdmissionLimits admission)
    : store_(store), queue_(queue), admission_(admission) {}

StudyManager::~StudyManager() { stop(); }

void StudyManager::start() { thread_ = std::thread([this] { loop(); }); }

void StudyManager::stop() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void StudyManager::notify() {
  {
    std::lock_guard<std::mutex> g(mu_);
    wake_ = true;
  }
  cv_.notify_all();
}

void StudyManager::loop() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stopping_) {
    cv_.wait_for(lk, kStudyPoll, [this] { return wake_ || stopping_; });
    if (stopping_) break;
    wake_ = false;
    lk.unlock();
    step();
    lk.lock();
  }
}

void StudyManager::step() {
  std::vector<std::string> ids;
  try {
    ids = store_.studies().running_studies();
  } catch (const std::exception& e) {
    Log::debug(std::string("studies: cannot read the store: ") + e.what());
    return;
  }
  for (const auto& id : ids) {
    try {
      plan(id);
    } catch (const StoreError& e) {
      Log::debug("study " + id + ": store fault, planned again later: " + e.what());
    } catch (const std::exception& e) {
      Log::error("study " + id + ": cannot plan: " + e.what());
    }
  }
}

std::optional<analysis::RunDigest> StudyManager::digest_of(const std::string& run_id,
                                                           const analysis::FilterOptions& filter) {
  const std::string key = run_id + "|" + analysis::to_string(filter.mode) + "|" + (filter.use_window ? "w" : "i") +
                          "|" + std::to_string(filter.threshold);
  if (auto it = digests_.find(key); it != digests_.end()) return it->second;
  std::optional<analysis::RunDigest> d;
  if (auto blob = store_.blobs().result(run_id)) {
    try {
      d = analysis::digest_run(nlohmann::json::parse(blob_text(*blob)), filter, run_id);
    } catch (const std::exception& e) {
      Log::warn("run " + run_id + ": no digest for its study: " + e.what());
    }
  }
  digests_[key] = d;
  return d;
}

std::optional<std::string> StudyManager::batch_refusal(const std::vector<RunRow>& runs,
                                                       const std::vector<RunSpec>& added) const {
  std::vector<RunSpec> so_far;
  try {
    for (const auto& r : runs)
      if (r.state != RunState::Cancelled) so_far.push_back(run_spec_from_json(r.params));
    admit_study_batch(so_far, added, admission_);
  } catch (const ApiError& e) {
    return "the next " + std::to_string(added.size()) +
           " runs are refused by the daemon's admission limits for the study's " +
           std::to_string(so_far.size() + added.size()) + " runs in all: " + e.detail();
  } catch (const ValidationError& e) {
    return "a run of the study does not validate: " + std::string(e.what());
  }
  return std::nullopt;
}

void StudyManager::end_study(const std::string& id, StudyState state, const std::string& reason, double spent,
                             nlohmann::json& progress) {
  progress["decisions"].push_back(
      {{"cpu_seconds", spent}, {"action", "stop"}, {"state", to_string(state)}, {"reason", reason}});
  if (store_.studies().update_study(id, state, reason, progress))
    Log::info("study " + id + ": " + to_string(state) + ": " + reason);
}

void StudyManager::plan(const std::string& id) {
  const auto row = store_.studies().get_study(id);
  if (!row || row->state != StudyState::Running) return;
  if (study_kind_of(row->request) == StudyKind::CriticalForce) return plan_critical(*row);
  const StudyRequest req = study_request_from_json(row->request);
  const auto runs = store_.studies().study_runs(id);
  auto tally = tally_runs(req, runs, [&](const std::string& run_id) { return digest_of(run_id, req.filter); });
  if (!tally) return;
  const double spent = tally->spent;

  analysis::StudyPlanInput in;
  for (auto& [_, r] : tally->by_rate) in.rates.push_back(r);
  in.target = req.target;
  in.strategy = req.strategy;
  in.budget_left = req.budget_cpu_seconds - spent;
  // The free workers: the daemon's slots less the study's runs in flight.
  const int slots = static_cast<int>(queue_.slots());
  const int running = tally->running;
  if (running > 0 && slots - running < 1) return;
  in.batch = std::max(1, slots - running);
  const FieldRange& rates = run_parameter("shear_rate").range;
  in.shear_rate_min = rates.lo;
  in.shear_rate_max = rates.hi;
  const analysis::StudyPlan plan = analysis::plan_study(in);
  if (plan.verdict == analysis::StudyVerdict::Running && plan.actions.empty()) return;  // waits for its runs

  nlohmann::json progress = sigma_a_progress(row->progress, req, plan, *tally);
  if (plan.verdict != analysis::StudyVerdict::Running)
    return end_study(id, study_state(plan.verdict), plan.reason, spent, progress);

  // The batch, and the study's runs so far with it admitted as one sweep; a refusal ends the study (its runs
  // in flight finish as ordinary runs).
  SigmaABatch batch;
  try {
    batch = sigma_a_batch(req, plan, tally->next_seed, spent);
  } catch (const ValidationError& e) {
    return end_study(id, StudyState::OutOfReach, "a run of the study does not validate: " + std::string(e.what()),
                     spent, progress);
  }
  if (auto refused = batch_refusal(runs, batch.specs))
    return end_study(id, StudyState::OutOfReach, *refused, spent, progress);
  for (auto& d : batch.decisions) progress["decisions"].push_back(std::move(d));
  if (store_.studies().add_study_runs(id, batch.specs, req.priority, progress)) {
    Log::info("study " + id + ": " + std::to_string(batch.specs.size()) + " more runs (" + plan.reason + ")");
    queue_.notify();
  }
}

}  // namespace wetgran::server
