#include "server_url.h"

#include <algorithm>
#include <cctype>

#include "errors.h"

namespace wgclient {
namespace {

[[noreturn]] void bad(const std::string& text, const std::string& why) {
  throw UsageError("--server '" + text + "': " + why + " (expected http://HOST:PORT, e.g. " + kDefaultServer + ")");
}

bool valid_port(const std::string& p) {
  if (p.empty() || p.size() > 5 || !std::all_of(p.begin(), p.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  const long v = std::stol(p);
  return v >= 1 && v <= 65535;
}

}  // namespace

std::string ServerUrl::authority() const {
  const std::string h = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  return port == "80" ? h : h + ":" + port;
}

ServerUrl parse_server_url(const std::string& text) {
  std::string rest = text;
  if (const auto p = rest.find("://"); p != std::string::npos) {
    std::string scheme = rest.substr(0, p);
    std::transform(scheme.begin(), scheme.end(), scheme.begin(), [](unsigned char c) { return std::tolower(c); });
    if (scheme == "https") bad(text, "https is not supported, the daemon speaks plain HTTP");
    if (scheme != "http") bad(text, "unknown scheme '" + scheme + "'");
    rest = rest.substr(p + 3);
  }
  ServerUrl u;
  const auto slash = rest.find('/');
  std::string hostport = rest.substr(0, slash);
  if (slash != std::string::npos) u.prefix = rest.substr(slash);
  while (!u.prefix.empty() && u.prefix.back() == '/') u.prefix.pop_back();
  if (u.prefix.find_first_of("?#") != std::string::npos) bad(text, "no query or fragment allowed");
  if (hostport.find('@') != std::string::npos) bad(text, "no user info allowed (use --token)");
  if (!hostport.empty() && hostport.front() == '[') {
    const auto close = hostport.find(']');
    if (close == std::string::npos) bad(text, "unterminated IPv6 address");
    u.host = hostport.substr(1, close - 1);
    const std::string after = hostport.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') bad(text, "garbage after the IPv6 address");
      u.port = after.substr(1);
    }
  } else {
    const auto colon = hostport.rfind(':');
    u.host = hostport.substr(0, colon);
    if (colon != std::string::npos) u.port = hostport.substr(colon + 1);
    else u.port = "80";
  }
  if (u.port.empty()) u.port = "80";
  if (u.host.empty()) bad(text, "no host");
  if (u.host.find_first_of(" \t") != std::string::npos) bad(text, "blank in the host name");
  if (!valid_port(u.port)) bad(text, "port '" + u.port + "' is not in 1..65535");
  u.text = "http://" + u.authority() + u.prefix;
  return u;
}

}  // namespace wgclient
