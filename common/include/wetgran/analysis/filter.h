// Uniform-shear filter (docs/analysis.md, paper §III.C): one decision per snapshot from its 10-stripe v_y profile.
//
// Stripe k = 0..9 has centre x_k = (k + 1/2) L/10 and ideal velocity w_k = shear_rate (x_k - L/2)
// (units.h). The deviation of stripe k is |u_k - w_k| in units of a mode-dependent scale:
//   local     (the paper's literal reading): scale_k = |w_k|. The central stripes
//             k = 4, 5 have |w_k| = shear_rate L/20, a ninth of the outermost one, so the test is strictest
//             there; it is kept literally.
//   amplitude (the default here): scale_k = |shear_rate| L/2, the same for every stripe.
// A snapshot is accepted when max_k deviation_k <= threshold (default 0.3, i.e. +-30 %).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

namespace wetgran::analysis {

enum class FilterMode { Local, Amplitude };  // "local" or "amplitude" (the default, see docs/analysis.md)

struct FilterOptions {
  // Amplitude, not the paper's literal "local": calibrated against the paper's rejection rates (docs/analysis.md,
  // docs/validation.md §1.3), the literal local reading rejects ~99 % of snapshots at every phi.
  FilterMode mode = FilterMode::Amplitude;
  double threshold = 0.3;   // relative deviation allowed (dimensionless)
  bool use_window = false;  // filter and average window-averaged snapshots instead of instantaneous ones

  bool operator==(const FilterOptions&) const = default;
};

// Parse "local"/"amplitude"; throws wetgran::ValidationError naming the field "filter".
FilterMode filter_mode_from_string(const std::string& s);
std::string to_string(FilterMode m);

// Throws wetgran::ValidationError("threshold") unless 0 < threshold < infinity.
void validate(const FilterOptions& opt);

// "instantaneous" or "window": which profiles and stresses a digest was made from.
std::string profile_source(const FilterOptions& opt);

// {mode, threshold, profiles}; and back (missing keys take the defaults).
nlohmann::json to_json(const FilterOptions& opt);
FilterOptions filter_options_from_json(const nlohmann::json& j);

// Ideal v_y at the centre of stripe k (D/tau).
double ideal_stripe_velocity(int k, double shear_rate, double L);

// max_k |u_k - w_k| / scale_k for the mode (dimensionless). +infinity when a value is not finite, or when a
// stripe deviates at all while its scale is zero (shear_rate = 0). Throws std::invalid_argument unless
// v_y has units::kStripes entries.
double profile_deviation(std::span<const double> v_y, double shear_rate, double L, FilterMode mode);

// Per-snapshot filter decision on one 10-stripe v_y profile. True = accepted (uniform shear).
bool accept_profile(const std::vector<double>& v_y, double shear_rate, double L, const FilterOptions& opt);

}  // namespace wetgran::analysis
