#include "wetgran/analysis/filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "wetgran/run_spec.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

FilterMode filter_mode_from_string(const std::string& s) {
  analysis_option("filter").read(s);  // throws for another name
  return s == "local" ? FilterMode::Local : FilterMode::Amplitude;
}

std::string to_string(FilterMode m) { return m == FilterMode::Local ? "local" : "amplitude"; }

void validate(const FilterOptions& opt) {
  analysis_option("threshold").read(opt.threshold);
}

std::string profile_source(const FilterOptions& opt) { return opt.use_window ? "window" : "instantaneous"; }

nlohmann::json to_json(const FilterOptions& opt) {
  return {{"mode", to_string(opt.mode)}, {"threshold", opt.threshold}, {"profiles", profile_source(opt)}};
}

FilterOptions filter_options_from_json(const nlohmann::json& j) {
  FilterOptions opt;
  if (!j.is_object()) throw ValidationError("filter", "must be an object", "{mode, threshold, profiles}");
  if (j.contains("mode")) {
    if (!j["mode"].is_string()) throw ValidationError("filter.mode", "must be a string", "\"local\", \"amplitude\"");
    opt.mode = filter_mode_from_string(j["mode"].get<std::string>());
  }
  if (j.contains("threshold")) {
    if (!j["threshold"].is_number())
      throw ValidationError("filter.threshold", "must be a number", analysis_option("threshold").allowed());
    opt.threshold = j["threshold"].get<double>();
  }
  if (j.contains("profiles")) {
    const auto& p = j["profiles"];
    if (p == "window")
      opt.use_window = true;
    else if (p == "instantaneous")
      opt.use_window = false;
    else
      throw ValidationError("filter.profiles", "unknown profile source " + p.dump(), "\"instantaneous\", \"window\"");
  }
  validate(opt);
  return opt;
}

double ideal_stripe_velocity(int k, double shear_rate, double L) {
  const double x_k = (k + 0.5) * L / units::kStripes;
  return shear_rate * (x_k - L / 2);
}

double profile_deviation(std::span<const double> v_y, double shear_rate, double L, FilterMode mode) {
  if (v_y.size() != static_cast<std::size_t>(units::kStripes))
    throw std::invalid_argument("a v_y profile must have " + std::to_string(units::kStripes) + " stripes, got " +
                                std::to_string(v_y.size()));
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double amplitude = std::abs(shear_rate) * L / 2;
  double worst = 0;
  for (int k = 0; k < units::kStripes; ++k) {
    const double u = v_y[static_cast<std::size_t>(k)];
    if (!std::isfinite(u)) return inf;  // a broken profile is never "uniform shear"
    const double w = ideal_stripe_velocity(k, shear_rate, L);
    const double scale = mode == FilterMode::Local ? std::abs(w) : amplitude;
    const double dev = std::abs(u - w);
    if (scale == 0) {
      if (dev > 0) return inf;  // no shear: any motion of a stripe is a deviation without scale
      continue;
    }
    worst = std::max(worst, dev / scale);
  }
  return worst;
}

bool accept_profile(const std::vector<double>& v_y, double shear_rate, double L, const FilterOptions& opt) {
  return profile_deviation(v_y, shear_rate, L, opt.mode) <= opt.threshold;
}

}  // namespace wetgran::analysis
