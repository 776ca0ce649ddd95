#include "wetgran/analysis/shear_band_result.h"

#include <nlohmann/json.hpp>

#include "analysis/json_out.h"
#include "analysis/json_read.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;
namespace jr = json_read;

namespace {

json to_json(const ShearBandRate& r) {
  return {{"shear_rate", num(r.shear_rate)},
          {"probability", num(r.probability)},
          {"probability_err", num(r.probability_err)},
          {"runs", r.runs},
          {"runs_failed", r.runs_failed},
          {"runs_without_accepted", r.runs_without_accepted},
          {"accepted", r.accepted},
          {"rejected", r.rejected}};
}

ShearBandRate rate_from_json(const json& j, const std::string& path) {
  ShearBandRate r;
  r.shear_rate = jr::number(j, "shear_rate", path);
  r.probability = jr::number_or_null(j, "probability", path);
  r.probability_err = jr::number_or_null(j, "probability_err", path);
  r.runs = jr::integer<int>(j, "runs", path);
  r.runs_failed = jr::integer<int>(j, "runs_failed", path);
  r.runs_without_accepted = jr::integer<int>(j, "runs_without_accepted", path);
  r.accepted = jr::integer<long>(j, "accepted", path);
  r.rejected = jr::integer<long>(j, "rejected", path);
  return r;
}

json to_json(const ShearBandPoint& p) {
  json by_rate = json::array();
  for (const auto& r : p.by_shear_rate) by_rate.push_back(to_json(r));
  return {{"phi", num(p.phi)},
          {"eps", num(p.eps)},
          {"L", num(p.L)},
          {"probability", num(p.probability)},
          {"probability_err", num(p.probability_err)},
          {"pooled_fraction", num(p.pooled_fraction)},
          {"runs", p.runs},
          {"runs_failed", p.runs_failed},
          {"accepted", p.accepted},
          {"rejected", p.rejected},
          {"by_shear_rate", std::move(by_rate)},
          {"warnings", p.warnings},
          {"options", to_json(p.options)}};
}

ShearBandPoint point_from_json(const json& j, const std::string& path) {
  ShearBandPoint p;
  p.phi = jr::number(j, "phi", path);
  p.eps = jr::number(j, "eps", path);
  p.L = jr::number(j, "L", path);
  p.probability = jr::number_or_null(j, "probability", path);
  p.probability_err = jr::number_or_null(j, "probability_err", path);
  p.pooled_fraction = jr::number_or_null(j, "pooled_fraction", path);
  p.runs = jr::integer<int>(j, "runs", path);
  p.runs_failed = jr::integer<int>(j, "runs_failed", path);
  p.accepted = jr::integer<long>(j, "accepted", path);
  p.rejected = jr::integer<long>(j, "rejected", path);
  const json& by_rate = jr::array(j, "by_shear_rate", path);
  for (std::size_t i = 0; i < by_rate.size(); ++i)
    p.by_shear_rate.push_back(rate_from_json(by_rate[i], jr::at(path, "by_shear_rate", i)));
  p.warnings = jr::strings(j, "warnings", path);
  if (j.contains("options"))
    p.options = option_choice_from_json(jr::object(j, "options", path), jr::join(path, "options"));
  return p;
}

}  // namespace

json to_json(const ShearBands& b) {
  json points = json::array();
  for (const auto& p : b.points) points.push_back(to_json(p));
  return {{"schema_version", kShearBandsSchemaVersion},
          {"kind", kShearBandsKind},
          {"filter", to_json(b.filter)},
          {"method", b.method},
          {"points", std::move(points)}};
}

ShearBands shear_bands_from_json(const json& j) {
  const std::string top;
  ShearBands b;
  jr::expect_integer(j, "schema_version", top, kShearBandsSchemaVersion);
  jr::expect_string(j, "kind", top, kShearBandsKind);
  b.filter = filter_options_from_json(jr::object(j, "filter", top));
  b.method = jr::string(j, "method", top);
  const json& points = jr::array(j, "points", top);
  for (std::size_t i = 0; i < points.size(); ++i) b.points.push_back(point_from_json(points[i], jr::at(top, "points", i)));
  return b;
}

}  // namespace wetgran::analysis
