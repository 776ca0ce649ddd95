// The state of a study (docs/api.md, Studies): running, or how it ended. Named once for the daemon, its
// store and the client.
#pragma once

#include "wetgran/support/enum_names.h"

namespace wetgran {

enum class StudyState { Running, Met, BudgetSpent, OutOfReach, ModelRejected, Cancelled };
inline constexpr auto kStudyStateNames = enum_names<StudyState>("study state", {{StudyState::Running, "running"},
                                                                               {StudyState::Met, "met"},
                                                                               {StudyState::BudgetSpent, "budget_spent"},
                                                                               {StudyState::OutOfReach, "out_of_reach"},
                                                                               {StudyState::ModelRejected, "model_rejected"},
                                                                               {StudyState::Cancelled, "cancelled"}});
inline const char* to_string(StudyState s) { return kStudyStateNames.to_string(s); }

}  // namespace wetgran
