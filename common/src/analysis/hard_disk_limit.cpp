#include "wetgran/analysis/hard_disk_limit.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "engine/time_step.h"
#include "analysis/text.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

using text::number;

double capillary_overlap_ratio(double eps, double C, double alpha) {
  if (!(eps > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double rupture_gap = eps / units::kCapillaryForce;
  return engine::static_capillary_overlap(C, alpha) / rupture_gap;
}

std::optional<std::string> hard_disk_warning(double eps, double C, double alpha) {
  const double ratio = capillary_overlap_ratio(eps, C, alpha);
  if (!(ratio > kHardDiskOverlapRatio)) return std::nullopt;
  return "outside the hard-disk limit: at C = " + number(C) + ", alpha = " + number(alpha) +
         " a bridge presses two disks to an overlap delta_s = " + number(ratio) +
         " s_c (its reach s_c = eps = " + number(eps) + " D), above " + number(kHardDiskOverlapRatio) +
         ": nu and the stresses depend on C here (docs/validation.md, Hardness); compare with harder disks";
}

std::optional<std::string> hard_disk_warning(double eps, const nlohmann::json& model_options) {
  if (!model_options.contains("C") || !model_options.contains("alpha")) return std::nullopt;
  return hard_disk_warning(eps, model_options["C"].get<double>(), model_options["alpha"].get<double>());
}

}  // namespace wetgran::analysis
