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

double stripe_centre(int k, double L) { return (k + 0.5) * L / units::kStripes; }

double ideal_stripe_velocity(int k, double shear_rate, double L) { return shear_rate * (stripe_centre(k, L) - L / 2); }

double stripe_scale(int k, double shear_rate, double L, FilterMode mode) {
  return mode == FilterMode::Local ? std::abs(ideal_stripe_velocity(k, shear_rate, L)) : std::abs(shear_rate) * L / 2;
}

std::array<double, units::kStripes> stripe_deviations(std::span<const double> v_y, double shear_rate, double L,
                                                      FilterMode mode) {
  if (v_y.size() != static_cast<std::size_t>(units::kStripes))
    throw std::invalid_argument("a v_y profile must have " + std::to_string(units::kStripes) + " stripes, got " +
                                std::to_string(v_y.size()));
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, units::kStripes> out{};
  for (int k = 0; k < units::kStripes; ++k) {
    const double u = v_y[static_cast<std::size_t>(k)];
    double& d = out[static_cast<std::size_t>(k)];
    if (!std::isfinite(u)) {
      d = std::numeric_limits<double>::quiet_NaN();  // a broken profile is never "uniform shear"
      continue;
    }
    const double diff = u - ideal_stripe_velocity(k, shear_rate, L);
    const double scale = stripe_scale(k, shear_rate, L, mode);
    if (scale == 0)
      d = diff == 0 ? 0.0 : std::copysign(inf, diff);  // no shear: any motion is a deviation without scale
    else
      d = diff / scale;
  }
  return out;
}

double profile_deviation(std::span<const double> v_y, double shear_rate, double L, FilterMode mode) {
  double worst = 0;
  for (const double d : stripe_deviations(v_y, shear_rate, L, mode)) {
    if (std::isnan(d)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(d));
  }
  return worst;
}

bool accept_profile(const std::vector<double>& v_y, double shear_rate, double L, const FilterOptions& opt) {
  return profile_deviation(v_y, shear_rate, L, opt.mode) <= opt.threshold;
}

}  // namespace wetgran::analysis
