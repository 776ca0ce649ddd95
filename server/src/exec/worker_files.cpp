#include "exec/worker_files.h"

#include <fstream>
#include <sstream>

namespace wetgran::server {

namespace fs = std::filesystem;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::optional<nlohmann::json> read_json(const fs::path& path) {
  // Parsed from the file as it is read: a result's text is never in memory next to its document.
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string log_tail(const fs::path& path) {
  auto text = read_file(path);
  if (!text) return {};
  std::string s = *text;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  if (auto nl = s.rfind('\n'); nl != std::string::npos) s = s.substr(nl + 1);
  // progress bars use '\r'
  if (auto cr = s.rfind('\r'); cr != std::string::npos) s = s.substr(cr + 1);
  if (s.size() > 300) s = s.substr(s.size() - 300);
  return s;
}

std::optional<Progress> read_progress(const fs::path& path) {
  auto p = read_json(path);
  if (!p || !p->is_object()) return std::nullopt;
  try {
    Progress pr;
    pr.fraction = p->value("progress", 0.0);
    pr.step = p->value("step", std::int64_t{0});
    pr.steps_total = p->value("steps", std::int64_t{0});
    pr.wall_seconds = p->value("wall_seconds", 0.0);
    return pr;
  } catch (const std::exception&) {
    return std::nullopt;  // a field of the wrong type: advisory data, ignore it
  }
}

}  // namespace wetgran::server
