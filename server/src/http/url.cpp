#include "http/url.h"

#include "http/problem.h"

namespace wetgran::server {

std::optional<std::string> percent_decode(std::string_view s, bool plus_is_space) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hex(s[i + 1]), lo = hex(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

Target parse_target(std::string_view target) {
  if (target.empty() || target.front() != '/')
    throw bad_request("request target must be an absolute path", "target", "origin-form: /path?query");
  Target t;
  const auto q = target.find('?');
  std::string_view raw_path = target.substr(0, q);
  if (const auto hash = raw_path.find('#'); hash != std::string_view::npos) raw_path = raw_path.substr(0, hash);
  auto path = percent_decode(raw_path, false);
  if (!path || path->find('\0') != std::string::npos)
    throw bad_request("malformed percent-encoding in the path", "target", "RFC 3986 percent-encoding");
  t.path = *path;
  // Segments from the raw path, so an encoded '/' (%2F) stays inside its segment.
  std::size_t start = 1;
  while (start <= raw_path.size()) {
    auto end = raw_path.find('/', start);
    if (end == std::string_view::npos) end = raw_path.size();
    auto seg = percent_decode(raw_path.substr(start, end - start), false);
    if (!seg) throw bad_request("malformed percent-encoding in the path", "target", "RFC 3986 percent-encoding");
    if (!seg->empty() || end < raw_path.size()) t.segments.push_back(*seg);
    start = end + 1;
  }
  if (q != std::string_view::npos) {
    std::string_view qs = target.substr(q + 1);
    if (const auto hash = qs.find('#'); hash != std::string_view::npos) qs = qs.substr(0, hash);
    std::size_t pos = 0;
    while (pos <= qs.size()) {
      auto amp = qs.find('&', pos);
      if (amp == std::string_view::npos) amp = qs.size();
      const auto item = qs.substr(pos, amp - pos);
      if (!item.empty()) {
        const auto eq = item.find('=');
        auto key = percent_decode(item.substr(0, eq), true);
        auto value = eq == std::string_view::npos ? std::optional<std::string>("") : percent_decode(item.substr(eq + 1), true);
        if (!key || !value || key->find('\0') != std::string::npos || value->find('\0') != std::string::npos)
          throw bad_request("malformed percent-encoding in the query", "query", "RFC 3986 percent-encoding");
        t.query.emplace_back(std::move(*key), std::move(*value));
      }
      pos = amp + 1;
    }
  }
  return t;
}

}  // namespace wetgran::server
