// How far a wet run is from the hard-disk limit (docs/analysis.md, Hard-disk limit). A bridge pulls two
// disks together with F_cap until their repulsion balances it, at the overlap delta_s = (F_cap / k)^(1/alpha)
// of two small disks (k = C sqrt(R_s/2), engine/time_step.h); the bridge reaches to the gap s_c = eps / F_cap
// (capillary_bridge.h). Where delta_s is not small against s_c, the model is not that of hard disks with
// bridges: the rupture rate nu and the stresses depend on the hardness C (docs/validation.md, Hardness), so
// the analyses of such runs say so.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace wetgran::analysis {

// delta_s / s_c (dimensionless) for eps > 0; NaN for dry runs (eps = 0: no bridge).
double capillary_overlap_ratio(double eps, double C, double alpha);

// The analyses warn above this ratio: at 0.07 (eps 0.05, C 1e4) sigma_a is that of ten-times-harder disks
// within its error; at 0.36 (eps 0.01, C 1e4) nu is 11 % above that of C 1e6 (docs/validation.md, Hardness).
inline constexpr double kHardDiskOverlapRatio = 0.1;

// The warning of an analysis of runs at (eps, C, alpha) when their ratio exceeds kHardDiskOverlapRatio;
// nullopt otherwise and for dry runs.
std::optional<std::string> hard_disk_warning(double eps, double C, double alpha);

// The same warning for the model options of runs at eps (a JSON object with the run parameters C and alpha,
// model_options.h); nullopt also when either is absent.
std::optional<std::string> hard_disk_warning(double eps, const nlohmann::json& model_options);

}  // namespace wetgran::analysis
