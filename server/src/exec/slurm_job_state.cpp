#include "exec/slurm_job_state.h"

namespace wetgran::server::slurm {

std::string_view state_word(std::string_view s) { return s.substr(0, s.find_first_of(" +")); }

std::optional<JobState> job_state(std::string_view s) { return kJobStateNames.find(state_word(s)); }

Phase phase_of(const std::string& slurm_state) {
  const auto state = job_state(slurm_state);
  if (!state) return Phase::Unknown;
  switch (*state) {
    case JobState::Pending:
    case JobState::Configuring:
    case JobState::Requeued:
    case JobState::RequeueHold:
    case JobState::RequeueFed:
    case JobState::ResvDelHold:
    case JobState::Suspended:
    case JobState::Stopped: return Phase::Pending;
    case JobState::Running:
    case JobState::Completing:
    case JobState::Signaling:
    case JobState::StageOut:
    case JobState::Resizing: return Phase::Running;
    case JobState::Completed: return Phase::Completed;
    case JobState::Cancelled: return Phase::Cancelled;
    case JobState::Failed:
    case JobState::Timeout:
    case JobState::NodeFail:
    case JobState::OutOfMemory:
    case JobState::Preempted:
    case JobState::BootFail:
    case JobState::Deadline:
    case JobState::Revoked:
    case JobState::SpecialExit: return Phase::Failed;
  }
  return Phase::Unknown;
}

bool is_final(Phase p) { return p == Phase::Completed || p == Phase::Failed || p == Phase::Cancelled; }

std::optional<Stage> next_stage(Stage from, StageEvent event) {
  switch (event) {
    case StageEvent::Accepted:
      if (from == Stage::Waiting) return Stage::Submitted;
      return std::nullopt;
    case StageEvent::Ended:
      if (from == Stage::Submitted || from == Stage::ResultOnly) return Stage::Waiting;
      return std::nullopt;
    case StageEvent::Cancel:
      if (from == Stage::Submitted) return Stage::Cancelling;
      if (from == Stage::Waiting || from == Stage::ResultOnly) return Stage::Cancelled;
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace wetgran::server::slurm
