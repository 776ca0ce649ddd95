#include "http/router.h"

namespace wetgran::server {

void Router::add(std::string method, std::string_view pattern, std::vector<std::string> query, Handler handler,
                 RouteThread thread) {
  Route r;
  r.method = std::move(method);
  r.pattern = std::string(pattern);
  r.query = std::move(query);
  std::size_t start = 1;
  while (start <= pattern.size()) {
    auto end = pattern.find('/', start);
    if (end == std::string_view::npos) end = pattern.size();
    if (end > start) r.segments.emplace_back(pattern.substr(start, end - start));
    start = end + 1;
  }
  r.handler = std::move(handler);
  r.thread = thread;
  routes_.push_back(std::move(r));
}

Router::Match Router::match(const std::string& method, const std::vector<std::string>& segments) const {
  Match m;
  for (const auto& r : routes_) {
    if (r.segments.size() != segments.size()) continue;
    PathParams params;
    bool ok = true;
    for (std::size_t i = 0; i < segments.size() && ok; ++i) {
      const auto& p = r.segments[i];
      if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
        ok = !segments[i].empty();
        params.push_back(segments[i]);
      } else {
        ok = p == segments[i];
      }
    }
    if (!ok) continue;
    if (!m.path_known) m.path_known = true;
    if (m.allowed.find(r.method) == std::string::npos) {
      m.allowed += (m.allowed.empty() ? "" : ", ") + r.method;
      if (r.method == "GET") m.allowed += ", HEAD";
    }
    if (!m.handler && (r.method == method || (method == "HEAD" && r.method == "GET"))) {
      m.handler = &r.handler;
      m.query = &r.query;
      m.thread = r.thread;
      m.params = std::move(params);
    }
  }
  return m;
}

std::vector<std::pair<std::string, std::string>> Router::routes() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& r : routes_) out.emplace_back(r.method, r.pattern);
  return out;
}

std::vector<std::string> Router::query_parameters(std::string_view method, std::string_view pattern) const {
  for (const auto& r : routes_)
    if (r.method == method && r.pattern == pattern) return r.query;
  return {};
}

}  // namespace wetgran::server
