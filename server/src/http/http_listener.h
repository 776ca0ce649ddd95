// HttpListener: accepts connections on one endpoint and starts an HttpSession for each.
#pragma once

#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/system/error_code.hpp>

#include "http/http_session.h"

namespace wetgran::server {

class HttpListener : public std::enable_shared_from_this<HttpListener> {
 public:
  HttpListener(boost::asio::io_context& ioc, const Api& api, const HttpOptions& options, SessionRegistry& registry);

  // Opens, binds and listens; the error says why not (address in use, ...).
  boost::system::error_code listen(const boost::asio::ip::tcp::endpoint& endpoint);
  void run();   // starts accepting
  void stop();  // closes the acceptor (thread-safe)
  unsigned short port() const { return port_; }

 private:
  void do_accept();

  boost::asio::io_context& ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  const Api& api_;
  const HttpOptions& options_;
  SessionRegistry& registry_;
  unsigned short port_ = 0;
};

// Parses "host:port" ("127.0.0.1:8080", "[::1]:8080", ":8080" = 127.0.0.1). Throws std::invalid_argument.
boost::asio::ip::tcp::endpoint parse_listen_address(const std::string& text);

}  // namespace wetgran::server
