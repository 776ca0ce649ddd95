#include "wetgran/analysis/filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "wetgran/run/run_spec.h"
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

namespace {

using document::Field;
using document::Json;

// "mode" and "threshold", the same in both forms: the analysis options "filter" and "threshold".
template <class T>
Field<T> mode_field() {
  const Parameter& p = analysis_option("filter");
  return document::custom<T>(
      "mode", p.meaning, [&p] { return document::detail::words_schema(p.words); },
      [](const T& o) { return Json(to_string(o.mode)); },
      [&p](T& o, const Json& j, const std::string& path) {
        o.mode = filter_mode_from_string(document::detail::choice(j, "mode", path, p.words));
      });
}

template <class T>
Field<T> threshold_field() {
  Field<T> f = document::field<T, double>("threshold", &T::threshold, "", analysis_option("threshold").meaning);
  auto read = f.read;
  f.read = [read](T& o, const Json& j, const std::string& path) {
    read(o, j, path);
    try {
      validate(o);
    } catch (const ValidationError& e) {
      throw ValidationError(document::detail::join(path, "threshold"), e.detail(), e.allowed());
    }
  };
  return f;
}

}  // namespace

const document::Table<FilterOptions>& document_table(document::Tag<FilterOptions>) {
  using F = FilterOptions;
  static const std::vector<std::string> kProfiles = {"instantaneous", "window"};
  static const document::Table<F> t{
      "",
      "the uniform-shear filter a digest was made with",
      {document::if_present(mode_field<F>()), document::if_present(threshold_field<F>()),
       document::if_present(document::custom<F>(
           "profiles", "which profiles and stresses were filtered: the instantaneous or the window-averaged",
           [] { return document::detail::words_schema(kProfiles); }, [](const F& o) { return Json(profile_source(o)); },
           [](F& o, const Json& j, const std::string& path) {
             o.use_window = document::detail::choice(j, "profiles", path, kProfiles) == "window";
           }))}};
  return t;
}

const document::Table<FilterEcho>& document_table(document::Tag<FilterEcho>) {
  using F = FilterEcho;
  static const document::Table<F> t{
      "Filter",
      "the uniform-shear filter as the query gave it (the analysis options filter, threshold, window)",
      {mode_field<F>(), threshold_field<F>(),
       document::field<F, bool>("window", &F::use_window, "", analysis_option("window").meaning)}};
  return t;
}

nlohmann::json to_json(const FilterOptions& opt) { return document::write(opt); }

FilterOptions filter_options_from_json(const nlohmann::json& j) { return document::read<FilterOptions>(j, "filter"); }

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
