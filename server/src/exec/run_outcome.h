// RunOutcome: what the store records for a run whose computation has ended (or never started), made
// once from the executor's report, and the one store transaction that records it. Made separately from
// recording so that an outcome the store cannot take now (disk full) can be kept and recorded later.
#pragma once

#include <optional>
#include <string>

#include "exec/executor.h"
#include "store/store.h"

namespace wetgran::server {

struct RunOutcome {
  enum class Kind {
    Done,       // running -> done with `completion`
    Failed,     // running -> failed with `error`
    Requeued,   // running -> queued: interrupted (shutdown, or its worker by an outside signal); the attempt counts
    Unclaimed,  // running -> queued: the computation never started (or a worker fault); the attempt does not count
    Stopped,    // nothing to record: a user cancelled the run and the store already says so
  };
  Kind kind = Kind::Failed;
  std::optional<Completion> completion;  // Done
  std::string error;                     // Failed
  std::optional<std::string> note;       // Done, Failed: the result's checkpoint_note (RunRow::note)
  std::string requeued_because;          // Requeued, Unclaimed: for the log line
  double cpu_seconds = 0, wall_seconds = 0;
};

// The outcome of an executor's report. `cancelled_by_user`: the run was cancelled through the API;
// `shutting_down`: the daemon is stopping. A result that cannot be ingested makes the run fail.
RunOutcome make_run_outcome(const std::string& run_id, ExecutorOutcome outcome, bool cancelled_by_user,
                            bool shutting_down);

// Records it in one store transaction (refused without effect if the run is no longer running, e.g. it
// was cancelled meanwhile) and logs the transition. Throws StoreError if the store cannot be written;
// then nothing was recorded.
void record_outcome(Store& store, const std::string& run_id, const RunOutcome& outcome);

// "done", "failed", "queued", "unclaimed", "stopped": the outcome in log lines.
const char* to_string(RunOutcome::Kind kind);

}  // namespace wetgran::server
