// StudyManager: the daemon's side of studies (docs/api.md, Studies). A thread looks at every running study
// whenever it is notified and at least every kStudyPoll; a study with no run queued is refitted from its
// finished runs and planned (analysis/study_planner.h) with a batch of the workers its running runs leave
// free: it either ends (met, budget_spent, out_of_reach, model_rejected: only once no run is in flight),
// gets more runs, submitted as POST /v1/runs submits them, or waits for the runs in flight (the planner adds
// runs alongside them only when every rate of the design has 3 finished runs). A batch is admitted with the
// study's runs so far as one sweep (study_admission.h); a refused batch is not added and ends the study
// out_of_reach, with the admission's reason (its runs in flight finish as ordinary runs).
// A critical-force study (critical_study_request.h) is planned the same way by its own planner
// (analysis/critical_study_planner.h), once none of its runs is in flight; its extensions are submitted as
// POST /v1/runs/{id}/extend submits them.
// All of a study's state is in the store, so after a restart a running study is planned again from its runs.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <vector>

#include "exec/admission.h"
#include "store/run_record.h"
#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/analysis/digest.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/study_state.h"

namespace wetgran::server {

class Store;
struct StudyRow;
class RunQueue;

inline constexpr std::chrono::milliseconds kStudyPoll{500};

class StudyManager {
 public:
  StudyManager(Store& store, RunQueue& queue, AdmissionLimits admission);
  ~StudyManager();
  StudyManager(const StudyManager&) = delete;
  StudyManager& operator=(const StudyManager&) = delete;

  void start();
  void stop();    // waits for a planning pass in progress
  void notify();  // a study was created or a run finished
  // One pass over the running studies (what the thread does); errors are logged, not thrown.
  void step();

 private:
  void plan(const std::string& id);
  void plan_critical(const StudyRow& row);
  // Ends the study in `state`: its stop decision is recorded in progress.decisions (an array) with the CPU
  // seconds spent, and the study row is updated.
  void end_study(const std::string& id, StudyState state, const std::string& reason, double spent,
                 nlohmann::json& progress);
  // Why the batch `added` cannot join the study's runs (admission, validation), for its out_of_reach reason;
  // nullopt when it is admitted.
  std::optional<std::string> batch_refusal(const std::vector<RunRow>& runs, const std::vector<RunSpec>& added) const;
  // The digest of a done run under the study's filter (cached); nullopt when the result cannot be digested.
  std::optional<analysis::RunDigest> digest_of(const std::string& run_id, const analysis::FilterOptions& filter);
  // The digest of a done cosine run (cached); nullopt when the result cannot be digested.
  std::optional<analysis::CosineDigest> cosine_digest_of(const std::string& run_id);
  void loop();

  Store& store_;
  RunQueue& queue_;
  AdmissionLimits admission_;
  std::map<std::string, std::optional<analysis::RunDigest>> digests_;  // by run id and filter
  std::map<std::string, std::optional<analysis::CosineDigest>> cosine_digests_;  // by run id
  std::mutex mu_;
  std::condition_variable cv_;
  bool wake_ = true, stopping_ = false;
  std::thread thread_;
};

}  // namespace wetgran::server
