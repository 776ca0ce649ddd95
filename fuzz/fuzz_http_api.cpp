// fuzz_http_api: raw bytes, as a client would send them on one connection, into the daemon's HTTP/1.1
// session (server/src/http_session.cpp: Beast's request parser with the daemon's header and body
// limits, 100-continue, pipelining, keep-alive) and on to Api::handle against a real store (see
// fuzz_daemon.h). The session runs on one end of a socketpair in this process; the other end sends the
// input, half-closes and reads every reply until the session closes. Each reply is parsed as an HTTP/1.1
// response and checked by check_response: a 500, a malformed response or a malformed problem document
// is a finding. Mutating requests need "Authorization: Bearer fuzz-token" (the seed corpus has it).
#include <signal.h>
#include <sys/socket.h>

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/http.hpp>

#include "fuzz_daemon.h"
#include "http_session.h"
#include "response_check.h"

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using namespace wetgran;

const server::HttpOptions kHttpOptions{};  // the daemon's defaults

// Sends `input` to a new session and returns everything it answered until it closed the connection.
std::string exchange(net::io_context& ioc, const server::Api& api, const std::string& input) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) fuzz::fail("socketpair failed");
  net::ip::tcp::socket server_end(ioc);
  server_end.assign(net::ip::tcp::v4(), fds[0]);  // the session only reads, writes and shuts down
  net::local::stream_protocol::socket client(ioc);
  client.assign(net::local::stream_protocol(), fds[1]);
  server::SessionRegistry registry;
  server::start_session(std::move(server_end), api, kHttpOptions, registry);
  std::string reply;
  net::async_write(client, net::buffer(input), [&](beast::error_code, std::size_t) {
    beast::error_code ec;
    client.shutdown(net::socket_base::shutdown_send, ec);
  });
  net::async_read(client, net::dynamic_buffer(reply), [](beast::error_code, std::size_t) {});
  ioc.run();
  ioc.restart();
  return reply;
}

// The methods of the requests in `input`, in order, as far as they parse, to know which replies answer
// a HEAD and so carry no body. A request that fails to parse still has its method once its start line
// was read (the session answers it with that method), else none.
std::vector<std::string> request_methods(const std::string& input) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < input.size()) {
    http::request_parser<http::string_body> p;
    p.body_limit(kHttpOptions.max_body_bytes);
    p.header_limit(static_cast<std::uint32_t>(kHttpOptions.max_header_bytes));
    p.eager(true);
    // One put with everything left, as Beast's read loop does with the bytes it has: need_more means the input
    // ends inside this request. (Putting the same bytes again, with nothing new, breaks the parser's contract;
    // Boost 1.81's chunk parser asserts on it.) A put that stops after the header leaves the body to the next.
    beast::error_code ec;
    while (!p.is_done() && at < input.size()) {
      const std::size_t n = p.put(net::buffer(input.data() + at, input.size() - at), ec);
      at += n;
      if (ec || n == 0) break;
    }
    if (!p.is_done()) {
      if (!p.get().method_string().empty()) out.emplace_back(p.get().method_string());
      return out;
    }
    out.emplace_back(p.get().method_string());
  }
  return out;
}

void check_replies(const std::string& input, const std::string& reply) {
  const auto methods = request_methods(input);
  std::size_t at = 0, answered = 0;
  while (at < reply.size()) {
    const bool head = answered < methods.size() && methods[answered] == "HEAD";
    http::response_parser<http::string_body> p;
    p.body_limit(boost::none);
    p.eager(true);
    if (head) p.skip(true);
    beast::error_code ec;
    while (!p.is_done()) {
      const std::size_t n = at < reply.size() ? p.put(net::buffer(reply.data() + at, reply.size() - at), ec) : 0;
      at += n;
      if (at >= reply.size() || (ec == http::error::need_more && n == 0)) {
        ec = {};
        if (!p.is_done()) p.put_eof(ec);
        if (!p.is_done() && !ec) ec = http::error::partial_message;
      }
      if (ec == http::error::need_more) ec = {};
      if (ec) fuzz::fail("malformed HTTP response: " + ec.message(), reply.substr(std::min(at, reply.size())));
    }
    const auto& res = p.get();
    const int status = static_cast<int>(res.result_int());
    if (status == 100) continue;  // the interim answer to "Expect: 100-continue"
    ++answered;
    fuzz::check_response(
        {status, res[http::field::content_type], res.body(), res[http::field::content_encoding], head}, input);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::signal(SIGPIPE, SIG_IGN);
  fuzz::FuzzDaemon::instance();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static net::io_context ioc;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string reply = exchange(ioc, fuzz::FuzzDaemon::instance().api(), input);
  check_replies(input, reply);
  return 0;
}
