// Socket-free HTTP messages: what the router sees and returns. The session converts between these and
// Boost.Beast's messages, so handlers are plain functions from request to response (unit-testable).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wetgran::server {

struct HttpRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // origin-form: "/v1/runs?state=done"
  std::vector<std::pair<std::string, std::string>> headers;  // names in lower case
  std::string body;
  std::string remote;  // peer address, for logs

  std::optional<std::string_view> header(std::string_view lower_name) const {
    for (const auto& [k, v] : headers)
      if (k == lower_name) return std::string_view(v);
    return std::nullopt;
  }
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers: Location, Allow, ...
  std::string body;
  bool close = false;  // close the connection after this response
  // A body too large to build in memory (GET /v1/export): when set, `body` is unused and the session sends
  // the pieces this returns as they come (chunked transfer coding; HTTP/1.0: until the connection closes).
  // Each call sets `piece` to the next piece and returns true, or returns false at the end. A throw after
  // the first piece ends the connection without the last chunk, so the client sees an incomplete body.
  std::function<bool(std::string& piece)> stream;
  // The streamed body's size, when known before it is produced: then it is sent with this Content-Length and
  // without chunking (any HTTP version, keep-alive allowed), and a producer that fails or yields another size
  // ends the connection, so the client sees a body shorter than Content-Length.
  std::optional<std::uint64_t> stream_length;
  // Kept by the session until it has sent the whole response (or the connection ended), then released: a
  // place in a pool that bounds how many such responses are in memory at once (large_responses.h).
  std::shared_ptr<void> hold;

  HttpResponse& set(std::string name, std::string value) {
    headers.emplace_back(std::move(name), std::move(value));
    return *this;
  }
};

}  // namespace wetgran::server
