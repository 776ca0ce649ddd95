#include "api_support.h"

#include <charconv>
#include <cstdio>

#include "problem.h"

namespace wetgran::server {

HttpResponse json_response(int status, const nlohmann::json& body) {
  HttpResponse r;
  r.status = status;
  r.content_type = "application/json";
  r.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

HttpResponse problem_response(int status, const nlohmann::json& problem) {
  HttpResponse r = json_response(status, problem);
  r.content_type = kProblemContentType;
  return r;
}

namespace {

// Maximum nesting depth of arrays/objects, outside strings; stops early past `limit`.
int nesting_depth(const std::string& s, int limit) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escape = false;
  for (char c : s) {
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      max_depth = std::max(max_depth, ++depth);
      if (max_depth > limit) return max_depth;
    } else if (c == ']' || c == '}') --depth;
  }
  return max_depth;
}

}  // namespace

nlohmann::json parse_json_object(const HttpRequest& req) {
  const auto ct = req.header("content-type");
  std::string type = ct ? std::string(*ct) : std::string();
  if (auto semi = type.find(';'); semi != std::string::npos) type.resize(semi);
  while (!type.empty() && type.back() == ' ') type.pop_back();
  for (auto& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool json_type = type == "application/json" || (type.size() > 5 && type.ends_with("+json") &&
                                                         type.starts_with("application/"));
  if (!json_type)
    throw ApiError(415, "unsupported-media-type",
                   ct ? "request body must be JSON, got Content-Type '" + std::string(*ct) + "'"
                      : "request body must be JSON, but no Content-Type was given",
                   "Content-Type", "application/json");
  if (req.body.empty()) throw bad_request("request body is empty", "(body)", "a JSON object");
  constexpr int kMaxDepth = 64;
  if (nesting_depth(req.body, kMaxDepth) > kMaxDepth)
    throw bad_request("request body is nested too deeply", "(body)", "JSON nested at most 64 levels");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(req.body);
  } catch (const nlohmann::json::parse_error& e) {
    throw bad_request(std::string("request body is not valid JSON: ") + e.what(), "(body)", "a JSON object");
  }
  if (!j.is_object())
    throw bad_request(std::string("request body must be a JSON object, got ") + j.type_name(), "(body)",
                      "a JSON object");
  return j;
}

void check_run_id(const std::string& id) {
  bool ok = id.size() == 16;
  for (char c : id) ok = ok && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
  if (!ok) throw not_found("no run with id '" + id + "'", "id", "16 lower-case hex digits of an existing run");
}

std::int64_t parse_cursor(const std::optional<std::string>& cursor) {
  if (!cursor || cursor->empty()) return 0;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(cursor->data(), cursor->data() + cursor->size(), v);
  if (ec != std::errc() || p != cursor->data() + cursor->size() || v < 0)
    throw bad_request("malformed cursor '" + *cursor + "'", "cursor", "a next_cursor value from an earlier page");
  return v;
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace wetgran::server
