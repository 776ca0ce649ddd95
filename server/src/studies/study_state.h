// The study state a planner's verdict (analysis::StudyVerdict, analysis::CriticalVerdict) means; the state and
// its names are wetgran/study_state.h ("cancelled" is a user's, no planner's).
#pragma once

#include "wetgran/analysis/critical_study_planner.h"
#include "wetgran/analysis/study_planner.h"
#include "wetgran/study_state.h"

namespace wetgran::server {

using wetgran::kStudyStateNames;
using wetgran::StudyState;

StudyState study_state(analysis::StudyVerdict v);
StudyState study_state(analysis::CriticalVerdict v);

}  // namespace wetgran::server
