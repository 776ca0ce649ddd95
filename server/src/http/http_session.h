// HttpSession: one connection (Boost.Beast): read header -> (100-continue) -> read body -> handle ->
// write -> read again while keep-alive. A timeout on every read and write, a body limit on every
// parser, one request at a time (pipelined requests wait in the read buffer). The handler is the
// socket-free Api (Api::handle_async): an analysis request is computed on the Api's pool while the
// session holds no thread, and its response is written from the session's strand. SessionRegistry lets
// the daemon close idle connections on shutdown.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>

#include <boost/asio/ip/tcp.hpp>

namespace wetgran::server {

class Api;

struct HttpOptions {
  std::chrono::milliseconds timeout{30000};  // per read (header + body) and per write; also keep-alive idle
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_header_bytes = 16 * 1024;
};

class HttpSession;

class SessionRegistry {
 public:
  void add(const std::shared_ptr<HttpSession>& s);
  void remove(const HttpSession* s);
  // Every session finishes its current response, then closes; idle ones close now.
  void stop_all();
  std::size_t size() const;

 private:
  mutable std::mutex mu_;
  std::map<const HttpSession*, std::weak_ptr<HttpSession>> sessions_;
};

// Starts a session on an accepted socket.
void start_session(boost::asio::ip::tcp::socket socket, const Api& api, const HttpOptions& options,
                   SessionRegistry& registry);

}  // namespace wetgran::server
