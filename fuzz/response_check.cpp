#include "response_check.h"

#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "wetgran/support/gzip.h"
#include "http/problem.h"

namespace wetgran::fuzz {

namespace {

constexpr std::size_t kShown = 2000;  // bytes of a request or body printed with a finding

std::string shown(std::string_view s) {
  std::string out(s.substr(0, kShown));
  if (s.size() > kShown) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

bool string_or_null(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  return it != j.end() && (it->is_string() || it->is_null());
}

// Why `body` is not the problem document of `status`, or empty.
std::string problem_defect(int status, std::string_view body) {
  const auto j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded()) return "problem body is not JSON";
  if (!j.is_object()) return "problem body is not a JSON object";
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string() || !type->get<std::string>().starts_with("urn:wetgran:problem:"))
    return "problem 'type' is not a urn:wetgran:problem: string";
  const auto title = j.find("title");
  if (title == j.end() || !title->is_string() || title->get<std::string>().empty())
    return "problem 'title' is missing or empty";
  const auto st = j.find("status");
  if (st == j.end() || !st->is_number_integer() || st->get<int>() != status)
    return "problem 'status' differs from the HTTP status";
  const auto detail = j.find("detail");
  if (detail == j.end() || !detail->is_string() || detail->get<std::string>().empty())
    return "problem 'detail' is missing or empty";
  const auto instance = j.find("instance");
  if (instance == j.end() || !instance->is_string()) return "problem 'instance' is not a string";
  if (!string_or_null(j, "field") || !string_or_null(j, "allowed"))
    return "problem 'field' or 'allowed' is neither a string nor null";
  return {};
}

}  // namespace

void fail(const std::string& what, std::string_view context) {
  std::fprintf(stderr, "\nwetgran fuzz finding: %s\n%s\n", what.c_str(), shown(context).c_str());
  std::fflush(stderr);
  std::abort();
}

void check_response(const ResponseView& r, std::string_view request) {
  const std::string context = "--- request:\n" + shown(request) + "\n--- response " + std::to_string(r.status) +
                              " (" + std::string(r.content_type) + "):\n" + shown(r.body);
  if (r.status == 500) fail("500 Internal Server Error", context);
  if (r.status < 200 || r.status > 599) fail("status outside 200..599", context);
  if (r.content_type.empty()) fail("no Content-Type", context);
  if (r.head) return;
  if (r.status >= 400) {
    if (r.content_type != server::kProblemContentType) fail("error status without application/problem+json", context);
    if (auto defect = problem_defect(r.status, r.body); !defect.empty()) fail(defect, context);
    return;
  }
  if (!r.content_encoding.empty() && r.content_encoding != "gzip") fail("unknown Content-Encoding", context);
  if (r.content_type != "application/json") return;
  std::string decoded;
  if (r.content_encoding == "gzip") {
    try {
      decoded = gzip_decompress(r.body);
    } catch (const std::exception& e) {
      fail(std::string("Content-Encoding: gzip body does not decode: ") + e.what(), context);
    }
  }
  if (!nlohmann::json::accept(r.content_encoding == "gzip" ? std::string_view(decoded) : r.body))
    fail("application/json body is not JSON", context);
}

}  // namespace wetgran::fuzz
