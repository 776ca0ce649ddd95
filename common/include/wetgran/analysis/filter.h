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

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/support/document.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

enum class FilterMode { Local, Amplitude };

// Parse "local"/"amplitude"; throws wetgran::ValidationError naming the field "filter".
FilterMode filter_mode_from_string(const std::string& s);

struct FilterOptions {
  // Amplitude, not the paper's literal "local": calibrated against the paper's rejection rates (docs/analysis.md,
  // docs/validation.md §1.3), the literal local reading rejects ~99 % of snapshots at every phi.
  // Defaults: the analysis-option table (parameters/analysis_options.h).
  FilterMode mode = filter_mode_from_string(analysis_default<std::string>("filter"));
  double threshold = analysis_default<double>("threshold");  // relative deviation allowed (dimensionless)
  bool use_window = analysis_default<bool>("window");  // filter and average window-averaged snapshots

  bool operator==(const FilterOptions&) const = default;
};

std::string to_string(FilterMode m);

// Throws wetgran::ValidationError("threshold") unless 0 < threshold < infinity.
void validate(const FilterOptions& opt);

// "instantaneous" or "window": which profiles and stresses a digest was made from.
std::string profile_source(const FilterOptions& opt);

// The filter as the documents hold it, {mode, threshold, profiles} (`profiles`: profile_source), and back:
// missing keys take the defaults, errors name "filter.<field>".
nlohmann::json to_json(const FilterOptions& opt);
FilterOptions filter_options_from_json(const nlohmann::json& j);

// The filter as the daemon's answers echo the query, {mode, threshold, window}: the names of the analysis
// options (the Filter component of the OpenAPI document).
struct FilterEcho : FilterOptions {};

// Their tables (wetgran/support/document.h).
const document::Table<FilterOptions>& document_table(document::Tag<FilterOptions>);
const document::Table<FilterEcho>& document_table(document::Tag<FilterEcho>);

// Centre x_k of stripe k (D).
double stripe_centre(int k, double L);
// Ideal v_y at the centre of stripe k (D/tau).
double ideal_stripe_velocity(int k, double shear_rate, double L);
// The scale a deviation of stripe k is measured in for the mode (D/tau, >= 0).
double stripe_scale(int k, double shear_rate, double L, FilterMode mode);

// Signed relative deviation (u_k - w_k) / scale_k of every stripe (dimensionless): NaN where u_k is not
// finite, 0 where the scale is zero and the stripe does not deviate, +-infinity where it does. Throws
// std::invalid_argument unless v_y has units::kStripes entries.
std::array<double, units::kStripes> stripe_deviations(std::span<const double> v_y, double shear_rate, double L,
                                                      FilterMode mode);

// max_k |stripe_deviations_k| (dimensionless): +infinity when a value is not finite, or when a stripe
// deviates at all while its scale is zero (shear_rate = 0). Throws std::invalid_argument unless v_y has
// units::kStripes entries.
double profile_deviation(std::span<const double> v_y, double shear_rate, double L, FilterMode mode);

// Per-snapshot filter decision on one 10-stripe v_y profile. True = accepted (uniform shear).
bool accept_profile(const std::vector<double>& v_y, double shear_rate, double L, const FilterOptions& opt);

}  // namespace wetgran::analysis
