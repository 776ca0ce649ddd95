#include "http/beast_request.h"

#include <cctype>
#include <string_view>

#include <boost/beast/http/error.hpp>

namespace wetgran::server {

namespace http = boost::beast::http;

namespace {

constexpr const char* kHostAllowed = "exactly one Host header: host name, IPv4 address or [IP literal], optional :port";

// uri-host [":" port] of RFC 3986, checked by character class: unreserved, pct-encoded, sub-delims, and
// the brackets and colons of an IP literal. Refuses empty values, spaces, '/', '@', '?', '#', controls.
bool valid_host(std::string_view v) {
  if (v.empty()) return false;
  for (const char c : v) {
    const auto u = static_cast<unsigned char>(c);
    const bool ok = std::isalnum(u) || std::string_view("-._~%!$&'()*+,;=:[]").find(c) != std::string_view::npos;
    if (!ok || u >= 0x80) return false;
  }
  return true;
}

}  // namespace

HttpRequest to_http_request(http::request<http::string_body>&& req, std::string remote) {
  HttpRequest r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  int hosts = 0;
  for (const auto& f : req) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name == "host") {
      ++hosts;
      if (!valid_host(f.value()))
        throw bad_request("the Host header '" + std::string(f.value()) + "' is not a valid host", "Host", kHostAllowed);
    }
    r.headers.emplace_back(std::move(name), std::string(f.value()));
  }
  // A request body is framed by Content-Length or by chunked as the final coding; any other coding
  // leaves its length unknown (RFC 9112 §6.3), and the parser would read it as no body.
  if (req.find(http::field::transfer_encoding) != req.end() && !req.chunked())
    throw bad_request("Transfer-Encoding '" + std::string(req[http::field::transfer_encoding]) +
                          "' does not end in chunked",
                      "Transfer-Encoding", "chunked (as the final coding)");
  if (hosts > 1) throw bad_request("the request has " + std::to_string(hosts) + " Host headers", "Host", kHostAllowed);
  if (hosts == 0 && req.version() >= 11)
    throw bad_request("an HTTP/1.1 request needs a Host header", "Host", kHostAllowed);
  r.body = std::move(req.body());
  r.remote = std::move(remote);
  return r;
}

ApiError parse_failure(const boost::system::error_code& ec) {
  auto bad = [](std::string detail, std::string field, std::string allowed) {
    return bad_request("malformed HTTP request: " + std::move(detail), std::move(field), std::move(allowed));
  };
  if (ec.category() == http::make_error_code(http::error::bad_method).category()) {
    switch (static_cast<http::error>(ec.value())) {
      case http::error::bad_method: return bad("the method is not a token", "method", "GET, HEAD, POST, DELETE");
      case http::error::bad_target: return bad("the request target is malformed", "target", "origin-form: /path?query");
      case http::error::bad_version: return bad("the HTTP version is malformed", "version", "HTTP/1.0, HTTP/1.1");
      case http::error::bad_line_ending: return bad("a line does not end in CRLF", "(request)", "HTTP/1.1 (RFC 9112)");
      case http::error::bad_field: return bad("a header name is malformed", "headers", "RFC 9110 field names");
      case http::error::bad_value: return bad("a header value is malformed", "headers", "RFC 9110 field values");
      case http::error::bad_obs_fold: return bad("a header is folded over lines", "headers", "one line per header");
      case http::error::bad_content_length:
        return bad("Content-Length is not a valid length", "Content-Length", "one decimal byte count");
      case http::error::multiple_content_length:
        return bad("Content-Length is given more than once", "Content-Length", "one decimal byte count");
      case http::error::bad_transfer_encoding:
        return bad("Transfer-Encoding is malformed or given with Content-Length", "Transfer-Encoding",
                   "chunked, without Content-Length");
      case http::error::bad_chunk:
      case http::error::bad_chunk_extension: return bad("a chunk of the body is malformed", "body", "RFC 9112 chunks");
      case http::error::partial_message:
        return bad("the connection ended before the request was complete", "body", "the whole request");
      default: break;
    }
  }
  return bad("it cannot be parsed", "(request)", "HTTP/1.1 (RFC 9112)");
}

}  // namespace wetgran::server
