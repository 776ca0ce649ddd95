// The studies and study_runs tables (docs/api.md, Studies): a study's request as posted, its state (running or
// how it ended), the planner's last document (progress), and the runs it submitted, each with its runs in one
// transaction; the runs are shared with sweeps and other studies by run identity.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/run_rows.h"
#include "studies/study_state.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {

class StoreConnection;

// A study: its request as posted, its state (running or how it ended) and the planner's last document
// (progress: estimate, decisions, history).
struct StudyRow {
  std::int64_t seq = 0;
  std::string id;
  nlohmann::json request;
  StudyState state = StudyState::Running;
  std::string reason;
  double created_at = 0, updated_at = 0;
  nlohmann::json progress = nlohmann::json::object();
};

class StudyRows {
 public:
  // `runs` submits a study's runs inside the study's transaction.
  StudyRows(StoreConnection& conn, RunRows& runs) : conn_(conn), runs_(runs) {}

  // A running study and its starting runs (submitted as POST /v1/runs does, sharing existing runs), in one
  // transaction.
  std::pair<StudyRow, std::vector<SubmitOutcome>> create_study(const nlohmann::json& request,
                                                               const nlohmann::json& progress,
                                                               const std::vector<RunSpec>& specs, int priority);
  // More runs of a running study and its new progress, in one transaction; nullopt (nothing changed) when the
  // study is no longer running. parents, when given, has one entry per spec: the run it extends (as
  // RunRows::extend), or nullopt for a run from step 0.
  std::optional<std::vector<SubmitOutcome>> add_study_runs(const std::string& id, const std::vector<RunSpec>& specs,
                                                           int priority, const nlohmann::json& progress,
                                                           const std::vector<std::optional<std::string>>& parents = {});
  // A running study's progress and, unless state is Running, how it ended. False when it was not running.
  bool update_study(const std::string& id, StudyState state, const std::string& reason,
                    const nlohmann::json& progress);
  std::optional<StudyRow> get_study(const std::string& id);
  std::vector<StudyRow> list_studies(std::int64_t after_seq, int limit);
  std::vector<std::string> running_studies();
  // The study's runs in submission order.
  std::vector<RunRow> study_runs(const std::string& id);
  // Whether a run belongs to a sweep or to a study other than `study_id`.
  bool run_shared(const std::string& run_id, const std::string& study_id);

 private:
  StoreConnection& conn_;
  RunRows& runs_;
};

}  // namespace wetgran::server
