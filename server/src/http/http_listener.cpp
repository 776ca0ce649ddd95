#include "http/http_listener.h"

#include <charconv>
#include <stdexcept>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

#include "daemon/log.h"

namespace wetgran::server {

namespace net = boost::asio;
using tcp = net::ip::tcp;

HttpListener::HttpListener(net::io_context& ioc, const Api& api, const HttpOptions& options, SessionRegistry& registry)
    : ioc_(ioc), acceptor_(net::make_strand(ioc)), api_(api), options_(options), registry_(registry) {}

boost::system::error_code HttpListener::listen(const tcp::endpoint& endpoint) {
  boost::system::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (ec) return ec;
  acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (ec) return ec;
  acceptor_.bind(endpoint, ec);
  if (ec) return ec;
  acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return ec;
  port_ = acceptor_.local_endpoint(ec).port();
  return ec;
}

void HttpListener::run() { do_accept(); }

void HttpListener::stop() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ec;
    self->acceptor_.close(ec);
  });
}

void HttpListener::do_accept() {
  acceptor_.async_accept(net::make_strand(ioc_), [self = shared_from_this()](boost::system::error_code ec,
                                                                             tcp::socket socket) {
    if (ec == net::error::operation_aborted || !self->acceptor_.is_open()) return;
    if (ec) {
      Log::warn("accept failed: " + ec.message());
    } else {
      socket.set_option(tcp::no_delay(true), ec);
      start_session(std::move(socket), self->api_, self->options_, self->registry_);
    }
    self->do_accept();
  });
}

tcp::endpoint parse_listen_address(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("--listen must be host:port, got '" + text + "'");
  std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.empty()) host = "127.0.0.1";
  if (host == "localhost") host = "127.0.0.1";
  unsigned port = 0;
  auto [p, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || p != port_text.data() + port_text.size() || port > 65535)
    throw std::invalid_argument("--listen port must be 0..65535, got '" + port_text + "'");
  boost::system::error_code aec;
  auto addr = net::ip::make_address(host, aec);
  if (aec) throw std::invalid_argument("--listen host must be an IP address, got '" + host + "'");
  return tcp::endpoint(addr, static_cast<unsigned short>(port));
}

}  // namespace wetgran::server
