#include "exec/run_outcome.h"

#include "store/ingest.h"
#include "daemon/log.h"
#include "wetgran/run/run_result.h"

namespace wetgran::server {

const char* to_string(RunOutcome::Kind kind) {
  switch (kind) {
    case RunOutcome::Kind::Done: return "done";
    case RunOutcome::Kind::Failed: return "failed";
    case RunOutcome::Kind::Requeued: return "queued";
    case RunOutcome::Kind::Unclaimed: return "unclaimed";
    case RunOutcome::Kind::Stopped: return "stopped";
  }
  return "unknown";
}

RunOutcome make_run_outcome(const std::string& run_id, ExecutorOutcome outcome, bool cancelled_by_user,
                            bool shutting_down) {
  RunOutcome o;
  o.cpu_seconds = outcome.cpu_seconds;
  o.wall_seconds = outcome.wall_seconds;
  if (!outcome.worker_fault.empty()) {
    // Not the run's fault: it goes back to its place in the queue as if it had not been claimed.
    o.kind = cancelled_by_user ? RunOutcome::Kind::Stopped : RunOutcome::Kind::Unclaimed;
    o.requeued_because = outcome.worker_fault;
    return o;
  }
  if (!outcome.has_result) {
    o.kind = shutting_down && !cancelled_by_user ? RunOutcome::Kind::Requeued : RunOutcome::Kind::Failed;
    o.error = outcome.error;
    o.requeued_because = "interrupted by shutdown";
    return o;
  }
  const std::string status_text = outcome.result.value("status", std::string(to_string(RunStatus::Failed)));
  const std::optional<RunStatus> status = run_status_from_string(status_text);
  if (auto it = outcome.result.find("cpu_seconds");
      it != outcome.result.end() && it->is_number() && it->get<double>() > 0)
    o.cpu_seconds = it->get<double>();
  if (auto it = outcome.result.find("checkpoint_note"); it != outcome.result.end() && it->is_string())
    o.note = it->get<std::string>();
  if (status == RunStatus::Ok) {
    try {
      if (!outcome.bodies) throw std::runtime_error("the worker left no stored form of it");
      o.completion = make_completion(std::move(*outcome.bodies), run_id, o.cpu_seconds, o.wall_seconds);
      o.completion->note = o.note;
      o.kind = RunOutcome::Kind::Done;
    } catch (const std::exception& e) {
      o.kind = RunOutcome::Kind::Failed;
      o.error = std::string("the result could not be prepared for the store: ") + e.what();
    }
  } else if (status == RunStatus::Cancelled) {
    o.kind = cancelled_by_user ? RunOutcome::Kind::Stopped : RunOutcome::Kind::Requeued;
    o.requeued_because = outcome.stopped_from_outside
                             ? "its worker was stopped by a signal the daemon did not send; it continues from its "
                               "checkpoint"
                             : "interrupted by shutdown";
  } else {
    o.kind = RunOutcome::Kind::Failed;
    o.error = outcome.result.value("error", std::string());
    if (o.error.empty()) o.error = "engine reported status '" + status_text + "'";
  }
  return o;
}

void record_outcome(Store& store, const std::string& run_id, const RunOutcome& o) {
  switch (o.kind) {
    case RunOutcome::Kind::Done:
      if (store.runs().complete(run_id, *o.completion))
        Log::info("run " + run_id + " running -> done (" + std::to_string(o.wall_seconds) + " s wall)");
      else
        Log::info("run " + run_id + " finished after it was cancelled; result discarded");
      return;
    case RunOutcome::Kind::Failed:
      if (store.runs().fail(run_id, o.error, o.cpu_seconds, o.wall_seconds, o.note))
        Log::warn("run " + run_id + " running -> failed: " + o.error);
      return;
    case RunOutcome::Kind::Requeued:
      if (store.runs().requeue(run_id)) Log::info("run " + run_id + " running -> queued (" + o.requeued_because + ")");
      return;
    case RunOutcome::Kind::Unclaimed:
      if (store.runs().unclaim(run_id))
        Log::debug("run " + run_id + " running -> queued (not started" +
                   (o.requeued_because.empty() ? "" : ": " + o.requeued_because) + ")");
      return;
    case RunOutcome::Kind::Stopped:
      Log::info("run " + run_id + " computation stopped (cancelled)");
      return;
  }
}

}  // namespace wetgran::server
