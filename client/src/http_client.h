// A small synchronous HTTP/1.1 client on Boost.Beast: one connection per request, a deadline on every
// request, the bearer token on every request when one is given. Network failures become
// UnreachableError; HTTP error statuses are returned, not thrown (api.h decides what they mean).
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "server_url.h"

namespace wgclient {

struct HttpResponse {
  int status = 0;
  std::string content_type;
  std::string location;
  std::string body;
};

class HttpClient {
 public:
  HttpClient(ServerUrl url, std::optional<std::string> token,
             std::chrono::milliseconds timeout = std::chrono::seconds(60));

  // target: the path and query after the URL's prefix ("/v1/runs?state=done"). A body is sent as JSON.
  HttpResponse request(std::string_view method, const std::string& target,
                       const std::optional<std::string>& json_body = std::nullopt) const;

  // GET whose 2xx body goes to `sink` piece by piece as it arrives (a streamed export), never held whole; the
  // returned body is empty then. Any other status's body (a problem document) is returned whole instead. The
  // deadline applies to every read, not to the whole transfer.
  HttpResponse get_streamed(const std::string& target, const std::function<void(std::string_view)>& sink) const;

  const ServerUrl& url() const { return url_; }

 private:
  ServerUrl url_;
  std::optional<std::string> token_;
  std::chrono::milliseconds timeout_;
};

}  // namespace wgclient
