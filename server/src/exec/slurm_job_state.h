// Slurm's job states, named as squeue, scontrol and sacct print them, and what each means for a run; and the
// stage of a run the Slurm executor tracks, with its transition function.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "wetgran/support/enum_names.h"

namespace wetgran::server::slurm {

enum class JobState {
  Pending, Configuring, Requeued, RequeueHold, RequeueFed, ResvDelHold, Suspended, Stopped,  // waiting
  Running, Completing, Signaling, StageOut, Resizing,                                          // running
  Completed, Cancelled,                                                                         // ended
  Failed, Timeout, NodeFail, OutOfMemory, Preempted, BootFail, Deadline, Revoked, SpecialExit  // ended in failure
};
inline constexpr auto kJobStateNames = enum_names<JobState>(
    "Slurm job state",
    {{JobState::Pending, "PENDING"},         {JobState::Configuring, "CONFIGURING"},
     {JobState::Requeued, "REQUEUED"},       {JobState::RequeueHold, "REQUEUE_HOLD"},
     {JobState::RequeueFed, "REQUEUE_FED"},  {JobState::ResvDelHold, "RESV_DEL_HOLD"},
     {JobState::Suspended, "SUSPENDED"},     {JobState::Stopped, "STOPPED"},
     {JobState::Running, "RUNNING"},         {JobState::Completing, "COMPLETING"},
     {JobState::Signaling, "SIGNALING"},     {JobState::StageOut, "STAGE_OUT"},
     {JobState::Resizing, "RESIZING"},       {JobState::Completed, "COMPLETED"},
     {JobState::Cancelled, "CANCELLED"},     {JobState::Failed, "FAILED"},
     {JobState::Timeout, "TIMEOUT"},         {JobState::NodeFail, "NODE_FAIL"},
     {JobState::OutOfMemory, "OUT_OF_MEMORY"}, {JobState::Preempted, "PREEMPTED"},
     {JobState::BootFail, "BOOT_FAIL"},      {JobState::Deadline, "DEADLINE"},
     {JobState::Revoked, "REVOKED"},         {JobState::SpecialExit, "SPECIAL_EXIT"}});

// The first word of Slurm's state text: squeue and scontrol may append a '+' or a reason ("CANCELLED by 0").
std::string_view state_word(std::string_view slurm_state);
// The state Slurm's text names; nullopt for a word outside the table (a state of a newer Slurm, or none).
std::optional<JobState> job_state(std::string_view slurm_state);

// What a Slurm state means for a run.
enum class Phase { Pending, Running, Completed, Failed, Cancelled, Unknown };
Phase phase_of(const std::string& slurm_state);  // "PENDING", "RUNNING", "COMPLETED", "TIMEOUT", ...; Unknown: no state
bool is_final(Phase p);

// Where a run the executor tracks stands:
//   Waiting    for the next job array (not submitted, or to be submitted again);
//   Submitted  a task of a job array, polled until it ends;
//   ResultOnly no job known (its record was lost) but its result is in the spool: ingested at the next poll;
//   Cancelling scancel was sent to its task, which is polled until it ends;
//   Cancelled  cancelled before Slurm had a task of it: finished at once as cancelled.
enum class Stage { Waiting, Submitted, ResultOnly, Cancelling, Cancelled };
enum class StageEvent {
  Accepted,   // sbatch gave the run's task an id
  Ended,      // its task ended in a state it is submitted again after (resubmittable): to be submitted again
  Cancel,     // the run was cancelled
};
// The stage after `event`; nullopt when the event does not apply to a run at `from` (a cancel already sent,
// a resubmission of a run being cancelled, ...).
std::optional<Stage> next_stage(Stage from, StageEvent event);

}  // namespace wetgran::server::slurm
