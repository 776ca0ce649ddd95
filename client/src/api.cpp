#include "api.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "errors.h"

namespace wgclient {

std::string percent_encode(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    }
  }
  return out;
}

Query& Query::add(const std::string& key, const std::string& value) {
  items_.emplace_back(key, value);
  return *this;
}

Query& Query::add(const std::string& key, double value) { return add(key, nlohmann::json(value).dump()); }

Query& Query::add_if(const std::string& key, const std::optional<std::string>& value) {
  return value ? add(key, *value) : *this;
}

Query& Query::add_if(const std::string& key, const std::optional<double>& value) {
  return value ? add(key, *value) : *this;
}

std::string Query::to_string() const {
  std::string out;
  for (const auto& [k, v] : items_) {
    out += out.empty() ? '?' : '&';
    out += percent_encode(k);
    out += '=';
    out += percent_encode(v);
  }
  return out;
}

bool is_run_id(const std::string& id) {
  if (id.size() != 16) return false;
  for (char c : id)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

nlohmann::json Api::get(const std::string& path, const Query& q) const {
  return call("GET", path + q.to_string(), std::nullopt);
}

nlohmann::json Api::get_pages(const std::string& path, const char* key, const Query& base, int limit) const {
  nlohmann::json all = nlohmann::json::array();
  std::optional<std::string> cursor;
  while (static_cast<int>(all.size()) < limit) {
    Query q = base;
    q.add("limit", std::to_string(std::min(1000, limit - static_cast<int>(all.size())))).add_if("cursor", cursor);
    const auto page = get(path, q);
    for (const auto& item : page.value(key, nlohmann::json::array())) all.push_back(item);
    if (!page.contains("next_cursor") || !page["next_cursor"].is_string()) break;
    cursor = page["next_cursor"].get<std::string>();
  }
  return all;
}

nlohmann::json Api::post(const std::string& path, const nlohmann::json& body) const {
  try {
    return call("POST", path, body.dump());
  } catch (ServerError& e) {
    e.set_request(body);
    throw;
  }
}

nlohmann::json Api::post_empty(const std::string& path) const { return call("POST", path, std::string("{}")); }

nlohmann::json Api::del(const std::string& path) const { return call("DELETE", path, std::nullopt); }

void Api::throw_problem(const HttpResponse& r) {
  nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  if (!j.is_object()) {
    // Not a problem document (a proxy's page, say): keep the status and the start of the body.
    std::string text = r.body.substr(0, 300);
    j = {{"status", r.status}, {"title", "HTTP " + std::to_string(r.status)}, {"detail", text}};
  }
  if (!j.contains("status")) j["status"] = r.status;
  throw ServerError(r.status, std::move(j));
}

void Api::get_streamed(const std::string& path, const Query& q,
                       const std::function<void(std::string_view)>& sink) const {
  const HttpResponse r = http_.get_streamed(path + q.to_string(), sink);
  if (r.status >= 300) throw_problem(r);
}

nlohmann::json Api::call(std::string_view method, const std::string& target,
                         const std::optional<std::string>& body) const {
  const HttpResponse r = http_.request(method, target, body);
  if (r.status >= 400) throw_problem(r);
  nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  if (j.is_discarded())
    throw ServerError(r.status, {{"status", r.status},
                                 {"title", "malformed answer"},
                                 {"detail", std::string(method) + " " + target + " answered " +
                                                std::to_string(r.status) + " with a body that is not JSON"}});
  return j;
}

}  // namespace wgclient
