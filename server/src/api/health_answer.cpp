#include "api/health_answer.h"

#include "wetgran/units.h"

namespace wetgran::server {

const document::Table<HealthAnswer>& document_table(document::Tag<HealthAnswer>) {
  using H = HealthAnswer;
  using document::choice;
  using document::field;
  using document::Json;
  using document::Null;
  auto runs = document::custom<H>(
      "runs", "the stored runs per state",
      [] { return Json{{"type", "object"}, {"additionalProperties", {{"type", "integer"}}}}; },
      [](const H& h) { return Json(h.runs); },
      [](H& h, const Json& j, const std::string& path) {
        const Json& o = document::detail::object(j, "runs", path);
        for (const auto& [state, n] : o.items())
          h.runs[state] = static_cast<int>(document::detail::integer(o, state, document::detail::join(path, "runs")));
      });
  static const document::Table<H> t{
      "Health",
      "the daemon's state: its versions, executor, runs, and whether the store and the workers work",
      {document::constant<H>("status", "ok", "the daemon answers"),
       field("version", &H::version, "", "the daemon's version"),
       field("engine_version", &H::engine_version, "", "the engine version of the runs it makes"),
       field("schema_version", &H::schema_version, "", "the store's schema version"),
       field("executor", &H::executor, "", "where runs execute: local or slurm"),
       field("workers", &H::workers, "",
             "the executor's slots: local worker slots (cores, --workers) or Slurm jobs at once (--slurm-max-jobs)"),
       field("running", &H::running, "", "runs the executor holds"),
       field("slots_in_use", &H::slots_in_use, "", "slots those runs take: a local run one per thread, a Slurm run one"),
       runs,
       field("outcomes_waiting", &H::outcomes_waiting, "", "finished runs whose outcome waits in memory to be stored"),
       choice("store", &H::store, {"ok", "write-failing"}, "whether writes to the store succeed"),
       field("store_reason", &H::store_reason, "", "why writes fail, while they do"),
       field("store_failing_since", &H::store_failing_since, "", "when writes started failing (ISO 8601 UTC)"),
       field("store_failed_writes", &H::store_failed_writes, "", "failed writes in the current episode", Null::Omit),
       choice("worker_start", &H::worker_start, {"ok", "failing"},
              "whether workers can be started: failing while the work directory takes no writes, the worker program "
              "cannot be executed or no process can be created; the runs then stay queued and are retried with "
              "back-off"),
       field("worker_reason", &H::worker_reason, "", "why workers cannot start, while they cannot (names no path)"),
       field("worker_failing_since", &H::worker_failing_since, "", "when workers stopped starting (ISO 8601 UTC)"),
       field("worker_failed_starts", &H::worker_failed_starts, "", "workers that could not start in the current episode",
             Null::Omit),
       field("uptime_seconds", &H::uptime_seconds, units::kCpuTimeUnit, "wall-clock seconds since the daemon started"),
       choice("auth", &H::auth, {"none", "bearer"}, "whether mutations need the bearer token")}};
  return t;
}

}  // namespace wetgran::server
