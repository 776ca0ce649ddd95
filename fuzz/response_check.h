// What every response of the daemon must be, whatever the request: never a 500 (an uncaught error),
// a status the daemon uses, and a well-formed body: an RFC 9457 problem+json document for every error
// status (type, title, status, detail, instance, field, allowed, as server/src/http/problem.h writes them),
// valid JSON (after gzip decoding, when so encoded) for a JSON success. A violation is a finding:
// fail() prints it and aborts, which libFuzzer reports as a crash together with the input.
#pragma once

#include <string>
#include <string_view>

namespace wetgran::fuzz {

// Prints "wetgran fuzz finding: <what>" and the context to stderr, then aborts.
[[noreturn]] void fail(const std::string& what, std::string_view context = {});

struct ResponseView {
  int status = 0;
  std::string_view content_type;
  std::string_view body;
  std::string_view content_encoding;  // "gzip" for a stored result sent as is, else empty
  bool head = false;                  // a response to HEAD: headers only
};

// Aborts through fail() unless the response is well-formed; `request` is shown with the finding.
void check_response(const ResponseView& r, std::string_view request);

}  // namespace wetgran::fuzz
