#include "study_view.h"

#include <cstdio>
#include <sstream>

#include "wetgran/study_state.h"

namespace wgclient {
namespace {

std::string num(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

std::string member(const nlohmann::json& s, const char* key) { return s.contains(key) ? num(s[key]) : "-"; }

}  // namespace

std::string study_progress_line(const nlohmann::json& s) {
  std::ostringstream line;
  line << s.value("id", std::string()) << " " << s.value("state", std::string());
  if (s.value("kind", std::string()) == "critical_force") {
    line << "  F_c " << member(s, "F_c") << " +- " << member(s, "F_c_err");
    const nlohmann::json b = s.contains("bracket") ? s["bracket"] : nlohmann::json();
    if (b.is_object()) line << "  bracket [" << num(b["lo"]) << ", " << num(b["hi"]) << "] width " << num(b["rel_width"]);
    else line << "  bracket -";
    const nlohmann::json target = s.contains("target") ? s["target"] : nlohmann::json::object();
    line << " (target " << member(target, "bracket_rel_width") << ")  hold " << member(s, "hold") << " tau";
  } else {
    line << "  sigma_a " << member(s, "sigma_a") << " +- " << member(s, "sigma_a_err") << " (target "
         << member(s, "target_err") << ")";
  }
  line << "  cpu " << member(s, "cpu_spent") << " of " << member(s, "budget_cpu_seconds") << " s";
  if (s.value("state", "") == to_string(wetgran::StudyState::Running) && s.contains("projected_cpu_to_target") &&
      s["projected_cpu_to_target"].is_number())
    line << "  (to target ~" << num(s["projected_cpu_to_target"]) << " s)";
  if (s.contains("runs")) line << "  " << s["runs"].size() << " runs";
  return line.str();
}

std::string survival_table(const nlohmann::json& s) {
  std::ostringstream out;
  if (!s.contains("forces") || !s["forces"].is_array()) return out.str();
  for (const auto& f : s["forces"]) {
    out << "  F " << num(f["force"]) << "  " << f.value("trajectories", 0) << " runs  flowing";
    for (const auto& p : f["survival"]) out << " " << num(p["flowing"]) << " @" << num(p["time"]);
    out << " (observed to " << num(f["observed_to"]) << " tau)\n";
  }
  return out.str();
}

}  // namespace wgclient
