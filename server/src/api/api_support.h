// Helpers shared by the API handlers: JSON responses, strict JSON request bodies, ids.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "http/http_message.h"

namespace wetgran::server {

HttpResponse json_response(int status, const nlohmann::json& body);
HttpResponse problem_response(int status, const nlohmann::json& problem);

// The one strict parser of request bodies. Content-Type must be application/json (415), the body
// non-empty (400), nested at most 64 deep (400), valid JSON (400, the detail gives the byte offset), with
// no key twice in one object (400, naming the key) and no number beyond the range of a double (422,
// naming its field: "phi", "phi[1]"), and an object (400). No message of the JSON library reaches the client.
nlohmann::json parse_json_object(const HttpRequest& req);

// A run id is 16 lower-case hex digits (the spec hash); anything else is an unknown id (404).
void check_run_id(const std::string& id);

// Cursor of keyset pagination: the decimal seq of the last item returned. Throws 400 if malformed.
std::int64_t parse_cursor(const std::optional<std::string>& cursor);

// Removes and returns the optional "priority" of a submission (422 unless an integer in range).
int take_priority(nlohmann::json& body);


}  // namespace wetgran::server
