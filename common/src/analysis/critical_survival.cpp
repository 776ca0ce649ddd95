#include "wetgran/analysis/critical_survival.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/json_out.h"

namespace wetgran::analysis {

std::vector<ForceSurvival> survival_curves(const std::vector<CriticalHeldRun>& held) {
  std::map<double, std::map<std::uint64_t, const CriticalHeldRun*>> newest;  // force -> seed -> run
  for (const auto& r : held) {
    if (!r.finished || !r.ok) continue;
    auto& slot = newest[r.force][r.seed];
    if (!slot || r.hold > slot->hold) slot = &r;
  }
  std::vector<ForceSurvival> out;
  for (const auto& [force, seeds] : newest) {
    ForceSurvival s;
    s.force = force;
    s.trajectories = int(seeds.size());
    s.observed_to = seeds.begin()->second->hold;
    std::vector<double> events;
    for (const auto& [_, r] : seeds) {
      s.observed_to = std::min(s.observed_to, r->hold);
      s.arrest_times.push_back(r->arrested ? std::optional<double>(r->arrest_time) : std::nullopt);
      if (r->arrested) events.push_back(r->arrest_time);
    }
    std::sort(events.begin(), events.end());
    s.curve.push_back({0, 1});
    int arrested = 0;
    for (double t : events) {
      if (t > s.observed_to) break;
      ++arrested;
      const double flowing = 1 - double(arrested) / s.trajectories;
      if (s.curve.back().time == t) s.curve.back().flowing = flowing;
      else s.curve.push_back({t, flowing});
    }
    if (s.curve.back().time < s.observed_to) s.curve.push_back({s.observed_to, s.curve.back().flowing});
    out.push_back(std::move(s));
  }
  return out;
}

nlohmann::json to_json(const ForceSurvival& s) {
  using json_out::num;
  nlohmann::json times = nlohmann::json::array(), curve = nlohmann::json::array();
  for (const auto& t : s.arrest_times) times.push_back(num(t));
  for (const auto& p : s.curve) curve.push_back({{"time", num(p.time)}, {"flowing", num(p.flowing)}});
  return {{"force", num(s.force)},
          {"trajectories", s.trajectories},
          {"observed_to", num(s.observed_to)},
          {"arrest_times", std::move(times)},
          {"survival", std::move(curve)}};
}

}  // namespace wetgran::analysis
