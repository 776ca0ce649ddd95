// POST /v1/runs/{id}/extend (docs/api.md, Extending a run): the run that continues a done run's trajectory to a
// longer strain (a cosine run: time), with the parent's snapshot spacing (wetgran/run/run_extension.h). Its id is
// the id a submit of its parameters gets: an existing run is returned, else a new one is queued with its parent.
#include <nlohmann/json.hpp>

#include "exec/admission.h"
#include "api/api.h"
#include "api/api_support.h"
#include "daemon/log.h"
#include "http/problem.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "wetgran/run/run_extension.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/edit_distance.h"

namespace wetgran::server {

HttpResponse Api::extend_run(const HttpRequest& req, const std::string& id) const {
  check_run_id(id);
  const auto parent = store_.runs().get_run(id);
  if (!parent) throw not_found("no run with id '" + id + "'", "id", "the id of an existing run");
  if (parent->state != RunState::Done)
    throw conflict("run " + id + " is " + std::string(to_string(parent->state)) + "; only done runs can be extended",
                   "state", "done");
  const RunSpec parent_spec = run_spec_from_json(parent->params);
  const std::string length = run_length_name(parent_spec);

  nlohmann::json body = parse_json_object(req);
  const int priority = take_priority(body);
  const std::string allowed = "{\"" + length + "\": number} and optionally \"priority\"";
  for (const auto& [key, value] : body.items())
    if (key != length)
      throw bad_request(unknown_name("field", key, {length, "priority"})
                            .value_or("'" + key + "' is not a field of an extension of a " +
                                      to_string(parent_spec.protocol) + " run (its length is '" + length + "')"),
                        key, allowed);
  const auto it = body.find(length);
  if (it == body.end() || !it->is_number())
    throw bad_request(std::string(it == body.end() ? "missing" : "not a number") + ": the " + length +
                          " the extended run ends at",
                      length, allowed);
  RunSpec child;
  try {
    child = extended_run(parent_spec, it->get<double>());
  } catch (const ValidationError& e) {
    throw bad_request(e.what(), e.field(), e.allowed());
  }
  admit_run(child, options_.admission);

  const SubmitOutcome out = store_.runs().extend(id, child, priority);
  nlohmann::json j = run_record_json(out.run, queue_.live(out.run.id));
  const bool reused = out.kind == SubmitKind::Existing;
  j["reused"] = reused;
  // Set when the length asked is off the parent's grid of snapshots (run_extension.h).
  if (const std::string note = extension_note(parent_spec, child); !note.empty()) j["extension_note"] = note;
  if (out.kind == SubmitKind::Created) Log::info("run " + out.run.id + " extends " + id + " -> queued");
  if (out.kind == SubmitKind::Requeued) Log::info("run " + out.run.id + " cancelled -> queued (extending " + id + ")");
  if (!reused) queue_.notify();
  auto resp = json_response(reused ? 200 : 201, j);
  resp.set("Location", "/v1/runs/" + out.run.id);
  return resp;
}

}  // namespace wetgran::server
