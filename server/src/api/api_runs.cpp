// Handlers of /v1/runs: submit, list, get, result, frame, cancel, retry.
#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "store/ingest.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "http/query.h"
#include "api/run_filter_query.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "store/stored_body.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {
int take_priority(nlohmann::json& body) {
  auto it = body.find("priority");
  if (it == body.end()) return 0;
  const std::string allowed = "integer [" + std::to_string(kPriorityMin) + ", " + std::to_string(kPriorityMax) + "]";
  if (!it->is_number_integer()) throw unprocessable("priority must be an integer", "priority", allowed);
  const bool too_big = it->is_number_unsigned() && it->get<unsigned long long>() > static_cast<unsigned>(kPriorityMax);
  const long long p = too_big ? kPriorityMax + 1LL : it->get<long long>();
  if (p < kPriorityMin || p > kPriorityMax)
    throw unprocessable("priority " + it->dump() + " is out of range", "priority", allowed);
  body.erase(it);
  return static_cast<int>(p);
}

HttpResponse Api::submit_run(const HttpRequest& req) const {
  nlohmann::json body = parse_json_object(req);
  const int priority = take_priority(body);
  const RunSpec spec = run_spec_from_json(body);
  admit_run(spec, options_.admission);
  const SubmitOutcome out = store_.runs().submit(spec, priority);
  nlohmann::json j = run_record_json(out.run, queue_.live(out.run.id));
  j["deduplicated"] = out.kind != SubmitKind::Created;
  if (out.kind == SubmitKind::Requeued) j["requeued"] = true;
  if (out.kind == SubmitKind::Created) Log::info("run " + out.run.id + " submitted -> queued");
  if (out.kind == SubmitKind::Requeued) Log::info("run " + out.run.id + " cancelled -> queued (resubmitted)");
  if (out.kind != SubmitKind::Existing) queue_.notify();
  auto resp = json_response(out.kind == SubmitKind::Existing ? 200 : 202, j);
  resp.set("Location", "/v1/runs/" + out.run.id);
  return resp;
}

HttpResponse Api::list_runs(const Query& q) const {
  const RunFilter f = run_filter_from_query(q);
  const int limit = static_cast<int>(q.integer("limit", 1, 1000, "integer [1, 1000]").value_or(100));
  const auto after = parse_cursor(q.text("cursor"));
  auto rows = store_.runs().list_runs(f, after, limit + 1);
  const bool more = static_cast<int>(rows.size()) > limit;
  if (more) rows.resize(static_cast<std::size_t>(limit));
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : rows) runs.push_back(run_record_json(r, queue_.live(r.id)));
  nlohmann::json j;
  j["runs"] = std::move(runs);
  j["next_cursor"] = more ? nlohmann::json(std::to_string(rows.back().seq)) : nlohmann::json(nullptr);
  return json_response(200, j);
}

HttpResponse Api::get_run(const std::string& id) const {
  check_run_id(id);
  auto row = store_.runs().get_run(id);
  if (!row) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  return json_response(200, run_record_json(*row, queue_.live(id)));
}

HttpResponse Api::get_result(const HttpRequest& req, const std::string& id, bool frame) const {
  check_run_id(id);
  auto ref = store_.blobs().blob_ref(id, frame);
  if (!ref) {
    auto row = store_.runs().get_run(id);
    if (!row) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
    if (row->state == RunState::Done)
      throw not_found("run " + id + " kept no frame (it ran with frame=false)", "frame", "runs with frame=true");
    throw conflict("run " + id + " is " + std::string(to_string(row->state)) + "; it has no " +
                       (frame ? "frame" : "result") + " yet",
                   "state", "done");
  }
  const auto accept = req.header("accept-encoding");
  return stored_body_response(store_, *ref, accept && accept->find("gzip") != std::string_view::npos);
}

HttpResponse Api::cancel_run(const std::string& id) const {
  check_run_id(id);
  auto out = store_.runs().cancel(id);
  if (out.status == Transition::NotFound) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  if (out.status == Transition::WrongState)
    throw conflict("run " + id + " is " + std::string(to_string(*out.previous)) + " and cannot be cancelled", "state",
                   "queued, running");
  if (out.previous == RunState::Running) queue_.stop_run(id);
  Log::info("run " + id + " " + std::string(to_string(*out.previous)) + " -> cancelled");
  return json_response(200, run_record_json(*out.run, std::nullopt));
}

HttpResponse Api::retry_run(const std::string& id) const {
  check_run_id(id);
  auto out = store_.runs().retry(id);
  if (out.status == Transition::NotFound) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  if (out.status == Transition::WrongState)
    throw conflict("run " + id + " is " + std::string(to_string(*out.previous)) + "; only failed or cancelled runs can be retried",
                   "state", "failed, cancelled");
  Log::info("run " + id + " " + std::string(to_string(*out.previous)) + " -> queued (retry)");
  queue_.notify();
  auto resp = json_response(202, run_record_json(*out.run, std::nullopt));
  resp.set("Location", "/v1/runs/" + id);
  return resp;
}

}  // namespace wetgran::server
