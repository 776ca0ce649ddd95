#include "studies/study_state.h"

namespace wetgran::server {

StudyState study_state(analysis::StudyVerdict v) {
  switch (v) {
    case analysis::StudyVerdict::Running: return StudyState::Running;
    case analysis::StudyVerdict::Met: return StudyState::Met;
    case analysis::StudyVerdict::BudgetSpent: return StudyState::BudgetSpent;
    case analysis::StudyVerdict::OutOfReach: return StudyState::OutOfReach;
    case analysis::StudyVerdict::ModelRejected: return StudyState::ModelRejected;
  }
  return StudyState::Running;
}

StudyState study_state(analysis::CriticalVerdict v) {
  switch (v) {
    case analysis::CriticalVerdict::Running: return StudyState::Running;
    case analysis::CriticalVerdict::Met: return StudyState::Met;
    case analysis::CriticalVerdict::BudgetSpent: return StudyState::BudgetSpent;
    case analysis::CriticalVerdict::OutOfReach: return StudyState::OutOfReach;
  }
  return StudyState::Running;
}

}  // namespace wetgran::server
