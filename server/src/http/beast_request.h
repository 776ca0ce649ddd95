// From a request parsed by Boost.Beast to the socket-free HttpRequest, with the rules of the message that
// the parser leaves to the server, and parse failures in our own words. No socket: a test or fuzz driver
// can run raw bytes through Beast's parser, this and Api::handle.
#pragma once

#include <string>

#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/system/error_code.hpp>

#include "http/http_message.h"
#include "http/problem.h"

namespace wetgran::server {

// The request, header names in lower case. Throws ApiError(400, field "Host") unless the Host header is
// present exactly once on HTTP/1.1 (at most once on HTTP/1.0) with a valid value (RFC 9112 §3.2):
// host name, IPv4 address or [IP literal], optionally ":port"; and ApiError(400, field
// "Transfer-Encoding") for a transfer coding other than chunked last (RFC 9112 §6.3).
HttpRequest to_http_request(boost::beast::http::request<boost::beast::http::string_body>&& req, std::string remote);

// The 400 problem for a request Beast could not parse, naming the part at fault ("method", "target",
// "headers", "Content-Length", ...). Limits (413, 431) are the session's, which knows them.
ApiError parse_failure(const boost::system::error_code& ec);

}  // namespace wetgran::server
