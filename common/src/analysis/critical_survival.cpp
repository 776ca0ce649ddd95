#include "wetgran/analysis/critical_survival.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "wetgran/units.h"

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

const document::Table<SurvivalPoint>& document_table(document::Tag<SurvivalPoint>) {
  using P = SurvivalPoint;
  using document::field;
  static const document::Table<P> t{
      "",
      "one step of the survival curve",
      {field("time", &P::time, units::kTimeUnit, "since the hold began"),
       field("flowing", &P::flowing, "", "fraction of the trajectories still flowing just after time")}};
  return t;
}

const document::Table<ForceSurvival>& document_table(document::Tag<ForceSurvival>) {
  using S = ForceSurvival;
  using document::field;
  static const document::Table<S> t{
      "ForceSurvival",
      "survival of the flow under one held force",
      {field("force", &S::force, units::kForceUnit, "the held force"),
       field("trajectories", &S::trajectories, "", "trajectories held at the force"),
       field("observed_to", &S::observed_to, units::kTimeUnit, "the shortest observed hold"),
       field("arrest_times", &S::arrest_times, units::kTimeUnit,
             "per trajectory in seed order, the time it arrested; null: flowing at its end"),
       field("survival", &S::curve, "", "from time 0, a step at each arrest, to observed_to")}};
  return t;
}

nlohmann::json to_json(const ForceSurvival& s) { return document::write(s); }

ForceSurvival force_survival_from_json(const nlohmann::json& j, const std::string& path) {
  return document::read<ForceSurvival>(j, path);
}

}  // namespace wetgran::analysis
