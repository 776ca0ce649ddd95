#include "http/http_session.h"

#include <cstdio>
#include <optional>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "api/api.h"
#include "http/beast_request.h"
#include "daemon/clock.h"
#include "daemon/log.h"
#include "http/problem.h"

namespace wetgran::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, const Api& api, const HttpOptions& options, SessionRegistry& registry)
      : stream_(std::move(socket)), api_(api), options_(options), registry_(registry) {
    beast::error_code ec;
    auto ep = stream_.socket().remote_endpoint(ec);
    remote_ = ec ? "?" : ep.address().to_string() + ":" + std::to_string(ep.port());
  }
  ~HttpSession() { registry_.remove(this); }

  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->do_read(); });
  }

  void stop() {
    net::post(stream_.get_executor(), [self = shared_from_this()] {
      self->stopping_ = true;
      if (!self->busy_) {
        beast::error_code ec;
        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
        self->stream_.close();
      }
    });
  }

 private:
  void do_read() {
    if (stopping_) return do_close();
    parser_.emplace();
    parser_->body_limit(options_.max_body_bytes);
    parser_->header_limit(static_cast<std::uint32_t>(options_.max_header_bytes));
    stream_.expires_after(options_.timeout);
    http::async_read_header(stream_, buffer_, *parser_,
                            [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    if (ec) return on_read_error(ec);
    busy_ = true;
    started_ = steady_now();
    const auto& req = parser_->get();
    if (auto len = parser_->content_length(); len && *len > options_.max_body_bytes)
      return send_problem(ApiError(413, "too-large", "request body of " + std::to_string(*len) + " bytes is too large",
                                   "body", "at most " + std::to_string(options_.max_body_bytes) + " bytes"));
    if (beast::iequals(req[http::field::expect], "100-continue")) {
      continue_.emplace(http::status::continue_, req.version());
      http::async_write(stream_, *continue_, [self = shared_from_this()](beast::error_code ec2, std::size_t) {
        if (ec2) return self->do_close();
        self->read_body();
      });
      return;
    }
    read_body();
  }

  void read_body() {
    stream_.expires_after(options_.timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read_error(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == net::error::operation_aborted || ec == net::error::eof ||
        ec == net::error::connection_reset || ec == beast::error::timeout || stopping_)
      return do_close();
    if (!busy_) started_ = steady_now();
    busy_ = true;
    if (ec == http::error::body_limit)
      return send_problem(ApiError(413, "too-large", "request body is too large", "body",
                                   "at most " + std::to_string(options_.max_body_bytes) + " bytes"));
    if (ec == http::error::header_limit)
      return send_problem(ApiError(431, "malformed-request", "request headers are too large", "headers",
                                   "at most " + std::to_string(options_.max_header_bytes) + " bytes"));
    return send_problem(parse_failure(ec));
  }

  void on_read(beast::error_code ec) {
    if (ec) return on_read_error(ec);
    auto& req = parser_->get();
    const bool keep_alive = req.keep_alive();
    const unsigned version = req.version();
    HttpRequest r;
    try {
      r = to_http_request(std::move(req), remote_);
    } catch (const ApiError& e) {
      return send_problem(e);
    }
    // The Api answers on this strand, or from an analysis pool thread: either way the response is sent
    // from this session's strand, and no thread waits for it meanwhile (busy_ stays set until it is sent).
    std::string method = r.method, target = r.target;
    api_.handle_async(std::move(r), [self = shared_from_this(), method = std::move(method),
                                     target = std::move(target), version, keep_alive](HttpResponse resp) {
      net::dispatch(self->stream_.get_executor(),
                    [self, resp = std::move(resp), method, target, version, keep_alive]() mutable {
                      self->send(std::move(resp), method, target, version, keep_alive);
                    });
    });
  }

  // Answers a request refused before it reached the Api, and closes the connection.
  void send_problem(const ApiError& e) {
    std::string method = "?", target = "?";
    unsigned version = 11;
    if (parser_) {  // what was parsed before the error (all of the header for a body-limit error)
      const auto& req = parser_->get();
      if (!req.method_string().empty()) method = std::string(req.method_string());
      if (!req.target().empty()) target = std::string(req.target());
      if (req.version() == 10) version = 10;
    }
    HttpResponse resp;
    resp.status = e.status();
    resp.content_type = kProblemContentType;
    resp.body = problem_json(e, target == "?" ? "" : target.substr(0, target.find('?')))
                    .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // the target may not be UTF-8
    resp.close = true;
    send(std::move(resp), method, target, version, false);
  }

  // The status line and headers of `resp`, for a whole or a streamed body.
  template <class Message>
  static void set_header(Message& res, const HttpResponse& resp, unsigned version) {
    res.version(version);
    res.result(static_cast<http::status>(resp.status));
    res.set(http::field::server, "wgserverd");
    res.set(http::field::content_type, resp.content_type);
    for (const auto& [k, v] : resp.headers) res.set(k, v);
  }

  void send(HttpResponse resp, const std::string& method, const std::string& target, unsigned version,
            bool keep_alive) {
    hold_ = std::move(resp.hold);
    if (resp.stream) return send_stream(std::move(resp), method, target, version, keep_alive);
    res_.emplace();
    auto& res = *res_;
    set_header(res, resp, version);
    const bool close = resp.close || !keep_alive || stopping_;
    res.keep_alive(!close);
    const std::size_t size = resp.body.size();
    if (method == "HEAD") {
      res.content_length(size);
    } else {
      res.body() = std::move(resp.body);
      res.prepare_payload();
    }
    log_line_ = method + " " + target + " " + std::to_string(resp.status) + " " + std::to_string(size) + "B";
    stream_.expires_after(options_.timeout);
    http::async_write(stream_, res, [self = shared_from_this(), close](beast::error_code ec, std::size_t) {
      self->on_write(ec, close);
    });
  }

  // A streamed body (HttpResponse::stream): the header, then each piece as it is produced, one write at a time
  // (so at most one piece is in memory): with its Content-Length when stream_length is set, else as chunks on
  // HTTP/1.1 or as raw bytes ended by closing the connection on HTTP/1.0. HEAD gets the header alone. A
  // failing producer or a shutdown ends the connection without the last chunk (or short of Content-Length).
  void send_stream(HttpResponse resp, const std::string& method, const std::string& target, unsigned version,
                   bool keep_alive) {
    stream_res_.emplace();
    auto& res = *stream_res_;
    set_header(res, resp, version);
    length_ = resp.stream_length;
    chunked_ = version >= 11 && !length_;
    const bool close = resp.close || !keep_alive || stopping_ || (!chunked_ && !length_);
    res.keep_alive(!close);
    if (chunked_) res.chunked(true);
    if (length_) res.content_length(*length_);
    producer_ = method == "HEAD" ? nullptr : std::move(resp.stream);
    streamed_ = 0;
    log_line_ = method + " " + target + " " + std::to_string(resp.status);
    stream_sr_.emplace(res);
    stream_.expires_after(options_.timeout);
    http::async_write_header(stream_, *stream_sr_, [self = shared_from_this(), close](beast::error_code ec, std::size_t) {
      if (ec) return self->end_stream(ec, close, "");
      self->write_piece(close);
    });
  }

  void write_piece(bool close) {
    if (!producer_) return end_stream({}, close, "");  // HEAD
    if (stopping_) return end_stream({}, true, "shutting down");
    bool more = false;
    piece_.clear();
    try {
      more = producer_(piece_);
    } catch (const std::exception& e) {
      Log::error("streamed body of " + log_line_ + " failed after " + std::to_string(streamed_) + "B: " + e.what());
      return end_stream({}, true, "body failed");
    }
    stream_.expires_after(options_.timeout);
    auto next = [self = shared_from_this(), close, more](beast::error_code ec, std::size_t) {
      if (ec || !more) return self->end_stream(ec, close, "");
      self->write_piece(close);
    };
    if (!more) {
      if (length_ && streamed_ != *length_) {
        Log::error("streamed body of " + log_line_ + " ended at " + std::to_string(streamed_) + "B of " +
                   std::to_string(*length_) + "B");
        return end_stream({}, true, "body short of its length");
      }
      if (chunked_) return net::async_write(stream_, http::make_chunk_last(), std::move(next));
      return end_stream({}, close, "");
    }
    streamed_ += piece_.size();
    if (length_ && streamed_ > *length_) {
      Log::error("streamed body of " + log_line_ + " is longer than its length " + std::to_string(*length_) + "B");
      return end_stream({}, true, "body over its length");
    }
    if (piece_.empty()) return net::post(stream_.get_executor(), [next]() mutable { next({}, 0); });
    if (chunked_) return net::async_write(stream_, http::make_chunk(net::buffer(piece_)), std::move(next));
    net::async_write(stream_, net::buffer(piece_), std::move(next));
  }

  // `aborted`: why the body was cut short (the connection is closed then), or empty.
  void end_stream(beast::error_code ec, bool close, const std::string& aborted) {
    log_line_ += " " + std::to_string(streamed_) + "B" + (aborted.empty() ? "" : " (" + aborted + ")");
    producer_ = nullptr;
    stream_sr_.reset();
    stream_res_.reset();
    piece_.clear();
    piece_.shrink_to_fit();
    on_write(ec, close || !aborted.empty());
  }

  void on_write(beast::error_code ec, bool close) {
    const double ms = std::chrono::duration<double, std::milli>(steady_now() - started_).count();
    if (Log::enabled(LogLevel::Info)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %.2fms", ms);
      Log::info(remote_ + " " + log_line_ + buf + (ec ? " (write failed: " + ec.message() + ")" : std::string()));
    }
    busy_ = false;
    res_.reset();
    hold_.reset();  // the response is sent (or its connection failed): another may take its place
    if (ec || close) return do_close();
    do_read();
  }

  // Lingering close: stop sending, then read and discard what the peer still sends (an oversized body
  // after a 413) until it closes, so that our last response is not lost to a TCP reset.
  void do_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (ec || stopping_) return stream_.close();
    drain_.resize(64 * 1024);
    drained_ = 0;
    stream_.expires_after(std::chrono::seconds(2));
    do_drain();
  }

  void do_drain() {
    stream_.async_read_some(net::buffer(drain_), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      self->drained_ += n;
      if (ec || self->drained_ > 8 * self->options_.max_body_bytes) return self->stream_.close();
      self->do_drain();
    });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  const Api& api_;
  const HttpOptions& options_;
  SessionRegistry& registry_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> res_;
  std::optional<http::response<http::empty_body>> continue_;
  std::shared_ptr<void> hold_;  // the response's HttpResponse::hold, until it is sent
  // a streamed response (send_stream)
  std::optional<http::response<http::empty_body>> stream_res_;
  std::optional<http::response_serializer<http::empty_body>> stream_sr_;
  std::function<bool(std::string&)> producer_;
  std::string piece_;
  std::size_t streamed_ = 0;
  bool chunked_ = false;
  std::optional<std::uint64_t> length_;  // the streamed body's Content-Length, if known
  std::string remote_, log_line_;
  std::vector<char> drain_;
  std::size_t drained_ = 0;
  std::chrono::steady_clock::time_point started_;
  bool busy_ = false;
  bool stopping_ = false;

  friend class SessionRegistry;
};

void SessionRegistry::add(const std::shared_ptr<HttpSession>& s) {
  std::lock_guard<std::mutex> g(mu_);
  sessions_[s.get()] = s;
}

void SessionRegistry::remove(const HttpSession* s) {
  std::lock_guard<std::mutex> g(mu_);
  sessions_.erase(s);
}

void SessionRegistry::stop_all() {
  std::vector<std::shared_ptr<HttpSession>> live;
  {
    std::lock_guard<std::mutex> g(mu_);
    for (auto& [p, w] : sessions_)
      if (auto s = w.lock()) live.push_back(std::move(s));
  }
  for (auto& s : live) s->stop();
}

std::size_t SessionRegistry::size() const {
  std::lock_guard<std::mutex> g(mu_);
  return sessions_.size();
}

void start_session(tcp::socket socket, const Api& api, const HttpOptions& options, SessionRegistry& registry) {
  auto s = std::make_shared<HttpSession>(std::move(socket), api, options, registry);
  registry.add(s);
  s->run();
}

}  // namespace wetgran::server
