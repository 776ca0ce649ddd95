#include "http_client.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "errors.h"

#ifndef WETGRAN_VERSION
#define WETGRAN_VERSION "0.0.0"
#endif

namespace wgclient {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
constexpr std::uint64_t kMaxBody = 1ull << 31;  // results with frames can be large; 2 GiB is a sanity bound
}

HttpClient::HttpClient(ServerUrl url, std::optional<std::string> token, std::chrono::milliseconds timeout)
    : url_(std::move(url)), token_(std::move(token)), timeout_(timeout) {}

HttpResponse HttpClient::request(std::string_view method, const std::string& target,
                                 const std::optional<std::string>& json_body) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  const auto fail = [&](const char* what) -> UnreachableError {
    std::string reason = ec == beast::error::timeout ? std::string("timed out") : ec.message();
    return UnreachableError(url_.text, std::string(what) + ": " + reason);
  };

  tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(url_.host, url_.port, ec);
  if (ec) throw fail("cannot resolve host");
  stream.expires_after(std::min<std::chrono::milliseconds>(timeout_, std::chrono::seconds(10)));
  stream.connect(endpoints, ec);
  if (ec) throw fail("cannot connect");

  http::request<http::string_body> req;
  req.method_string(method);
  req.target(url_.prefix + target);
  req.version(11);
  req.set(http::field::host, url_.authority());
  req.set(http::field::user_agent, "wgclient/" WETGRAN_VERSION);
  req.set(http::field::accept, "application/json, application/problem+json");
  req.set(http::field::connection, "close");
  if (token_) req.set(http::field::authorization, "Bearer " + *token_);
  if (json_body) {
    req.set(http::field::content_type, "application/json");
    req.body() = *json_body;
  }
  req.prepare_payload();

  stream.expires_after(timeout_);
  http::write(stream, req, ec);
  if (ec) throw fail("cannot send the request");
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(kMaxBody);
  if (method == "HEAD") parser.skip(true);
  http::read(stream, buffer, parser, ec);
  if (ec) throw fail("no complete answer");
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);

  auto& res = parser.get();
  HttpResponse out;
  out.status = static_cast<int>(res.result_int());
  out.content_type = std::string(res[http::field::content_type]);
  out.location = std::string(res[http::field::location]);
  out.body = std::move(res.body());
  return out;
}

}  // namespace wgclient
