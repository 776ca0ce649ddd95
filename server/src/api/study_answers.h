// The study documents of GET /v1/studies, GET /v1/studies/{id} and POST /v1/studies (docs/api.md, Studies),
// one typed answer per kind, each described by its field table (wetgran/support/document.h), from which its
// writer, its reader and its OpenAPI component (Study, CriticalForceStudy) come. The parts the study's
// planner stores as JSON (its decisions and history, a sigma_a study's estimate) are held as that JSON; a
// critical-force study's estimate and forces are the CriticalEstimate and ForceSurvival documents.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wetgran/analysis/critical_documents.h"
#include "wetgran/analysis/critical_survival.h"
#include "wetgran/analysis/study_planner.h"
#include "wetgran/study_state.h"
#include "wetgran/support/document.h"

namespace wetgran::server {

// The fields every study document holds.
struct StudyAnswerHead {
  std::string id;
  StudyState state = StudyState::Running;
  std::string reason;  // why the study ended (empty while running)
  std::string created_at, updated_at;  // ISO 8601 UTC
  document::Json request = document::Json::object();  // as posted
  document::Json point = document::Json::object();    // the point's run parameters
  double budget_cpu_seconds = 0;
  document::Json decisions = document::Json::array();  // the planner's, as stored
  document::Json history = document::Json::array();    // the estimate after each finished batch, as stored
  double cpu_spent = 0;
  std::optional<document::Json> counts, runs;  // with the study's runs only: per state, and their records
};

// A sigma_a study: sigma_a to a target error.
struct SigmaAStudyAnswer : StudyAnswerHead {
  analysis::StudyTargetKind target_kind = analysis::StudyTargetKind::Relative;
  double target_value = 0;
  std::optional<double> sigma_a, sigma_a_err;  // the estimate's while it is defined
  std::optional<double> target_err;            // the target as an absolute error at sigma_a now
  document::Json estimate;                     // the planner's estimate as stored; null before the first
  std::optional<double> projected_cpu_to_target;
};

// The bracket of F_c of a critical-force study's estimate.
struct CriticalStudyBracket {
  double lo = 0, hi = 0, rel_width = 0;
};

// A critical-force study: the bracket of F_c to a target width.
struct CriticalStudyAnswer : StudyAnswerHead {
  double target_rel_width = 0;
  std::optional<double> F_c, F_c_err;      // the estimate's while it is defined
  std::optional<CriticalStudyBracket> bracket;
  std::optional<double> hold;              // the estimate's hold
  std::optional<double> converged_hold;    // the hold at which the study was met
  std::optional<analysis::CriticalEstimate> estimate;  // none before the first plan
  std::vector<analysis::ForceSurvival> forces;
};

const document::Table<SigmaAStudyAnswer>& document_table(document::Tag<SigmaAStudyAnswer>);
const document::Table<CriticalStudyBracket>& document_table(document::Tag<CriticalStudyBracket>);
const document::Table<CriticalStudyAnswer>& document_table(document::Tag<CriticalStudyAnswer>);

}  // namespace wetgran::server
