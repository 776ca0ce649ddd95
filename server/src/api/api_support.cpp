#include "api/api_support.h"

#include <charconv>
#include <cstdio>
#include <set>
#include <vector>

#include "http/problem.h"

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

constexpr int kMaxDepth = 64;  // nesting of arrays and objects in a request body

// Watches nlohmann's parser event by event (its parser callback): refuses a key given twice in one object
// and nesting deeper than kMaxDepth as soon as they are read, and knows the path of the value being read
// ("phi", "phi[1]", "a.b") so that a number the parser cannot hold can be named.
class BodyShape {
 public:
  bool on_event(int depth, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        if (depth >= kMaxDepth)
          throw bad_request("request body is nested too deeply", "(body)",
                            "JSON nested at most " + std::to_string(kMaxDepth) + " levels");
        frames_.push_back({event == E::object_start, {}, {}, 0});
        break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw bad_request("key '" + path() + "' appears more than once in the request body", path(),
                            "each key at most once per object");
        break;
      }
      case E::value:
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().done;
        break;
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().done;
        break;
    }
    return true;  // keep every value
  }

  // The value being read: "(body)" at the top, then keys joined by '.' and list indices in brackets.
  std::string path() const {
    std::string p;
    for (const auto& f : frames_) {
      if (f.object) p += (p.empty() ? "" : ".") + f.key;
      else p += "[" + std::to_string(f.done) + "]";
    }
    return p.empty() ? "(body)" : p;
  }

 private:
  struct Frame {
    bool object;                 // else an array
    std::set<std::string> keys;  // of an object, so far
    std::string key;             // of an object: the key of the value being read
    std::size_t done;            // of an array: elements read so far = index of the one being read
  };
  std::vector<Frame> frames_;
};

// Where the parser stopped, in our words: nlohmann's byte count is 1-based and may be one past the end.
std::string syntax_error_detail(const std::string& body, std::size_t byte) {
  const std::size_t offset = byte > 0 ? byte - 1 : 0;
  if (offset >= body.size())
    return "request body is not valid JSON: it ends at byte offset " + std::to_string(body.size()) +
           " before the JSON value is complete";
  char buf[96];
  const auto c = static_cast<unsigned char>(body[offset]);
  if (c >= 0x20 && c < 0x7f)
    std::snprintf(buf, sizeof buf, "unexpected '%c' at byte offset %zu", c, offset);
  else
    std::snprintf(buf, sizeof buf, "unexpected byte 0x%02x at byte offset %zu", c, offset);
  return std::string("request body is not valid JSON: ") + buf;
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
  BodyShape shape;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(req.body, [&shape](int depth, nlohmann::json::parse_event_t event, nlohmann::json& v) {
      return shape.on_event(depth, event, v);
    });
  } catch (const nlohmann::json::parse_error& e) {
    throw bad_request(syntax_error_detail(req.body, e.byte), "(body)", "a JSON object");
  } catch (const nlohmann::json::out_of_range&) {  // the only one the parser throws: a number beyond double
    throw unprocessable("number in '" + shape.path() + "' is too large for a double", shape.path(),
                        "a finite number, magnitude below 1.8e308");
  } catch (const nlohmann::json::exception&) {
    throw bad_request("request body is not valid JSON", "(body)", "a JSON object");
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

}  // namespace wetgran::server
