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

namespace {

constexpr char kCannotResolve[] = "cannot resolve host";

UnreachableError unreachable(const ServerUrl& url, const char* what, const beast::error_code& ec) {
  std::string reason = ec == beast::error::timeout ? std::string("timed out") : ec.message();
  return UnreachableError(url.text, std::string(what) + ": " + reason, std::string_view(what) == kCannotResolve);
}

}  // namespace

HttpResponse HttpClient::get_streamed(const std::string& target,
                                      const std::function<void(std::string_view)>& sink) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(url_.host, url_.port, ec);
  if (ec) throw unreachable(url_, kCannotResolve, ec);
  stream.expires_after(std::min<std::chrono::milliseconds>(timeout_, std::chrono::seconds(10)));
  stream.connect(endpoints, ec);
  if (ec) throw unreachable(url_, "cannot connect", ec);

  http::request<http::empty_body> req{http::verb::get, url_.prefix + target, 11};
  req.set(http::field::host, url_.authority());
  req.set(http::field::user_agent, "wgclient/" WETGRAN_VERSION);
  req.set(http::field::connection, "close");
  if (token_) req.set(http::field::authorization, "Bearer " + *token_);
  stream.expires_after(timeout_);
  http::write(stream, req, ec);
  if (ec) throw unreachable(url_, "cannot send the request", ec);

  beast::flat_buffer buffer;
  http::response_parser<http::buffer_body> parser;
  parser.body_limit(boost::none);  // streamed: no bound on the whole, one piece in memory at a time
  http::read_header(stream, buffer, parser, ec);
  if (ec) throw unreachable(url_, "no complete answer", ec);
  HttpResponse out;
  out.status = static_cast<int>(parser.get().result_int());
  out.content_type = std::string(parser.get()[http::field::content_type]);
  const bool ok = out.status >= 200 && out.status < 300;
  std::string piece(64 * 1024, '\0');
  while (!parser.is_done()) {
    parser.get().body().data = piece.data();
    parser.get().body().size = piece.size();
    stream.expires_after(timeout_);
    http::read(stream, buffer, parser, ec);
    if (ec == http::error::need_buffer) ec = {};
    if (ec) throw unreachable(url_, "the answer ended before it was complete", ec);
    const std::size_t n = piece.size() - parser.get().body().size;
    if (n == 0) continue;
    if (ok) sink(std::string_view(piece.data(), n));
    else if (out.body.size() < kMaxBody) out.body.append(piece.data(), n);
  }
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  return out;
}

HttpResponse HttpClient::request(std::string_view method, const std::string& target,
                                 const std::optional<std::string>& json_body) const {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code ec;
  const auto fail = [&](const char* what) -> UnreachableError { return unreachable(url_, what, ec); };

  tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(url_.host, url_.port, ec);
  if (ec) throw fail(kCannotResolve);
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
