// The daemon's base URL (--server, WETGRAN_SERVER): http://host[:port][/prefix].
#pragma once

#include <string>

namespace wgclient {

inline constexpr const char* kDefaultServer = "http://127.0.0.1:8080";

struct ServerUrl {
  std::string host;    // name, IPv4 address, or IPv6 address without brackets
  std::string port;    // "8080"
  std::string prefix;  // path before /v1/..., without a trailing slash ("" or "/wetgran")
  std::string text;    // normalised, for messages: http://host:port/prefix

  // The Host header value (brackets around IPv6 addresses).
  std::string authority() const;
};

// Accepts "http://host:port", "http://host" (port 80), "host:port" (http assumed), a trailing slash
// and a path prefix. Throws UsageError on anything else (https included: the daemon speaks plain HTTP).
ServerUrl parse_server_url(const std::string& text);

}  // namespace wgclient
