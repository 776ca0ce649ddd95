// fuzz_http_api: raw bytes, as a client would send them on one connection, into the daemon's HTTP/1.1
// session (server/src/http/http_session.cpp: Beast's request parser with the daemon's header and body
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
#include "http/http_session.h"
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

// A request of the input as far as it parses: its method (empty when its start line was not taken), and
// whether it parsed whole.
struct SentRequest {
  std::string method;
  bool whole = false;
};

// The requests in `input`, in order, to know which replies answer a HEAD and so carry no body.
std::vector<SentRequest> sent_requests(const std::string& input) {
  std::vector<SentRequest> out;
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
    out.push_back({std::string(p.get().method_string()), p.is_done()});
    if (!p.is_done()) return out;
  }
  return out;
}

// One response from reply[at...], read as the answer to a HEAD (no body) or not; `ec` is set on a framing
// error, `end` is where the next response starts.
struct ParsedResponse {
  http::response<http::string_body> res;
  std::size_t end = 0;
  beast::error_code ec;
};

ParsedResponse parse_response(const std::string& reply, std::size_t at, bool head) {
  http::response_parser<http::string_body> p;
  p.body_limit(boost::none);
  p.eager(true);
  if (head) p.skip(true);
  ParsedResponse out;
  while (!p.is_done() && !out.ec) {
    const std::size_t n = at < reply.size() ? p.put(net::buffer(reply.data() + at, reply.size() - at), out.ec) : 0;
    at += n;
    if (at >= reply.size() || (out.ec == http::error::need_more && n == 0)) {
      out.ec = {};
      if (!p.is_done()) p.put_eof(out.ec);
      if (!p.is_done() && !out.ec) out.ec = http::error::partial_message;
    }
    if (out.ec == http::error::need_more) out.ec = {};
  }
  out.end = at;
  out.res = p.release();
  return out;
}

void check_replies(const std::string& input, const std::string& reply) {
  const auto requests = sent_requests(input);
  std::size_t at = 0, answered = 0;
  while (at < reply.size()) {
    const SentRequest* req = answered < requests.size() ? &requests[answered] : nullptr;
    bool head = req && req->method == "HEAD";
    ParsedResponse r = parse_response(reply, at, head);
    // A request that did not parse whole is answered as the session's parser saw it, which need not be how the
    // one put above saw it (the session parses the bytes as they arrive, and whether it has taken the start
    // line of a broken header depends on that): for it either framing is a valid answer. Its answer is the
    // last (the session closes after it), so the framing that reads the reply to its end is the one sent.
    if (req && !req->whole && (r.ec || r.end != reply.size())) {
      ParsedResponse other = parse_response(reply, at, !head);
      if (!other.ec && (r.ec || other.end == reply.size())) r = std::move(other), head = !head;
    }
    if (r.ec) fuzz::fail("malformed HTTP response: " + r.ec.message(), reply.substr(std::min(at, reply.size())));
    at = r.end;
    const int status = static_cast<int>(r.res.result_int());
    if (status == 100) continue;  // the interim answer to "Expect: 100-continue"
    ++answered;
    fuzz::check_response(
        {status, r.res[http::field::content_type], r.res.body(), r.res[http::field::content_encoding], head}, input);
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
