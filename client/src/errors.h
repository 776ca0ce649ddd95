// The three ways a command fails, each with its exit code (exit_codes.h). Thrown by the pieces,
// turned into a message and an exit code once, in main (error_report.h).
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace wgclient {

// Bad command line or input file: exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server answered with a 4xx/5xx: exit 1. `problem` is its RFC 9457 document (or a stand-in built
// from a body that was not JSON).
class ServerError : public std::runtime_error {
 public:
  ServerError(int status, nlohmann::json problem)
      : std::runtime_error(problem.value("detail", std::string("HTTP ") + std::to_string(status))),
        status_(status),
        problem_(std::move(problem)) {}
  int status() const { return status_; }
  const nlohmann::json& problem() const { return problem_; }
  // The JSON body of the request that was refused (null for a GET): tells a value the user gave from a default.
  const nlohmann::json& request() const { return request_; }
  void set_request(nlohmann::json body) { request_ = std::move(body); }

 private:
  int status_;
  nlohmann::json problem_;
  nlohmann::json request_;
};

// No HTTP answer at all (connection refused, name not resolved, timeout, connection dropped): exit 3.
// `unknown_host`: the URL's host name did not resolve, so no daemon can be started there as named.
class UnreachableError : public std::runtime_error {
 public:
  UnreachableError(std::string url, std::string reason, bool unknown_host = false)
      : std::runtime_error("cannot reach " + url + ": " + reason),
        url_(std::move(url)),
        reason_(std::move(reason)),
        unknown_host_(unknown_host) {}
  const std::string& url() const { return url_; }
  const std::string& reason() const { return reason_; }
  bool unknown_host() const { return unknown_host_; }

 private:
  std::string url_, reason_;
  bool unknown_host_;
};

}  // namespace wgclient
