// The state of a run in the daemon's queue (docs/api.md, Runs), named once for the daemon, its store and the
// client.
#pragma once

#include "wetgran/support/enum_names.h"

namespace wetgran {

enum class RunState { Queued, Running, Done, Failed, Cancelled };
inline constexpr auto kRunStateNames = enum_names<RunState>("run state", {{RunState::Queued, "queued"},
                                                                         {RunState::Running, "running"},
                                                                         {RunState::Done, "done"},
                                                                         {RunState::Failed, "failed"},
                                                                         {RunState::Cancelled, "cancelled"}});
inline const char* to_string(RunState s) { return kRunStateNames.to_string(s); }
// Done, failed and cancelled: the run has ended (a failed or cancelled one may be queued again).
inline bool has_ended(RunState s) { return s != RunState::Queued && s != RunState::Running; }

}  // namespace wetgran
