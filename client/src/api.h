// The daemon's REST API (docs/api.md) as the client sees it: JSON in, JSON out. A 4xx/5xx answer becomes a
// ServerError carrying the problem document; a network failure an UnreachableError (errors.h).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "http_client.h"

namespace wgclient {

// Query parameters in order; values are percent-encoded by to_string().
class Query {
 public:
  Query& add(const std::string& key, const std::string& value);
  Query& add(const std::string& key, double value);  // shortest round-trip decimal (exact-match filters)
  Query& add_if(const std::string& key, const std::optional<std::string>& value);
  Query& add_if(const std::string& key, const std::optional<double>& value);
  std::string to_string() const;  // "" or "?k=v&..."

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

std::string percent_encode(const std::string& s);

// 16 lower-case hex digits: a run; anything else is taken for a sweep id ("s12").
bool is_run_id(const std::string& id);

class Api {
 public:
  explicit Api(HttpClient http) : http_(std::move(http)) {}

  nlohmann::json get(const std::string& path, const Query& q = {}) const;
  nlohmann::json post(const std::string& path, const nlohmann::json& body) const;
  nlohmann::json post_empty(const std::string& path) const;
  nlohmann::json del(const std::string& path) const;

  // GET a streamed answer (GET /v1/export), its body given to `sink` as it arrives. A 4xx/5xx answer throws
  // ServerError as get() does, before anything reaches the sink.
  void get_streamed(const std::string& path, const Query& q, const std::function<void(std::string_view)>& sink) const;

  // GET a paged list (`key` holds the items, `next_cursor` the next page) until `limit` items or the end.
  nlohmann::json get_pages(const std::string& path, const char* key, const Query& q, int limit) const;

  const ServerUrl& url() const { return http_.url(); }

 private:
  nlohmann::json call(std::string_view method, const std::string& target, const std::optional<std::string>& body) const;
  [[noreturn]] static void throw_problem(const HttpResponse& r);
  HttpClient http_;
};

}  // namespace wgclient
