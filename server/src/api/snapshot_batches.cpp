#include "api/snapshot_batches.h"

#include <string>
#include <utility>

namespace wetgran::server {

using nlohmann::json;

json decode_in_snapshot_batches(std::string_view text, std::size_t batch_size,
                                const std::function<void(const json& params, json& snapshots)>& on_batch) {
  json params;  // null until read
  json batch = json::array();
  std::string key;  // the result's key being read
  bool flushed = false;
  const auto flush = [&] {
    on_batch(params, batch);
    batch = json::array();
    flushed = true;
  };
  // Depth 1 is a value of the result's object, depth 2 an element of one of its arrays or objects.
  const json::parser_callback_t keep = [&](int depth, json::parse_event_t event, json& parsed) {
    if (depth == 1 && event == json::parse_event_t::key) key = parsed.get<std::string>();
    if (key == "params" && depth == 1 && event == json::parse_event_t::object_end) params = parsed;
    if (key != "snapshots" || depth != 2) return true;
    if (event != json::parse_event_t::object_end && event != json::parse_event_t::value) return true;
    batch.push_back(std::move(parsed));
    if (batch.size() >= batch_size && !params.is_null()) flush();
    return false;
  };
  json rest = json::parse(text, keep);
  if (params.is_null() && rest.is_object() && rest.contains("params")) params = rest["params"];
  if (!batch.empty() || !flushed) flush();
  if (rest.is_object() && rest.contains("snapshots")) rest["snapshots"] = json::array();
  return rest;
}

json verdict_input(const json& params, json& snapshots) {
  json r = json::object();
  if (!params.is_null()) r["params"] = params;
  r["snapshots"] = std::move(snapshots);
  return r;
}

}  // namespace wetgran::server
