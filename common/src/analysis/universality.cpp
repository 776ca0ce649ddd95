#include "wetgran/analysis/universality.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <tuple>

#include "analysis/json_out.h"
#include "analysis/json_read.h"
#include "analysis/text.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;
using text::number;
namespace jr = json_read;

namespace {

std::string describe(const CriticalForce& c) {
  return "(phi = " + number(c.phi) + ", eps = " + number(c.eps) + ", L = " + number(c.L) + ")";
}

// One-parameter weighted least squares y = B x through the origin, in closed form (the two-parameter
// fit_offset_power of flow_curve_fit.h always fits an offset):
//   S = sum x^2/s^2,  B = (sum x y/s^2) / S,  var B = 1/S,  chi2 = sum (y - B x)^2/s^2.
struct ProportionalFit {
  double B = 0, B_err = 0, chi2 = 0;
};

ProportionalFit fit_proportional(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& s) {
  double S = 0, Sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (s[i] * s[i]);
    S += w * x[i] * x[i];
    Sxy += w * x[i] * y[i];
  }
  ProportionalFit f;
  f.B = Sxy / S;
  f.B_err = 1 / std::sqrt(S);
  for (std::size_t i = 0; i < x.size(); ++i) f.chi2 += std::pow((y[i] - f.B * x[i]) / s[i], 2);
  return f;
}

}  // namespace

Universality universality(std::span<const CriticalForce> points, std::optional<double> L, const TheoryParams& theory) {
  Universality u;
  u.L = L;
  u.phi_rcp = theory.phi_rcp;
  for (const auto& c : points)
    if (c.has_F_c() && (!L || same_value(c.L, *L))) u.points.push_back(c);
  std::stable_sort(u.points.begin(), u.points.end(), [](const CriticalForce& a, const CriticalForce& b) {
    return std::tie(a.L, a.eps, a.phi) < std::tie(b.L, b.eps, b.phi);
  });

  std::vector<double> g, nu, err, Ls;
  std::string no_error, no_theory, ramp_only;
  for (const auto& c : u.points) {
    if (!c.sustained_reading()) {
      ramp_only += (ramp_only.empty() ? "" : ", ") + describe(c);
    } else if (theory_domain_error(c.phi, c.eps, theory)) {
      no_theory += (no_theory.empty() ? "" : ", ") + describe(c);
    } else if (!(c.nu_cosine_err > 0) || !std::isfinite(c.nu_cosine_err)) {
      no_error += (no_error.empty() ? "" : ", ") + describe(c);
    } else {
      g.push_back(nu_theory_shape(c.phi, c.eps, theory));
      nu.push_back(c.nu_cosine);
      err.push_back(c.nu_cosine_err);
      if (std::none_of(Ls.begin(), Ls.end(), [&](double x) { return same_value(x, c.L); })) Ls.push_back(c.L);
    }
  }
  if (!ramp_only.empty())
    u.warnings.push_back("points with only the ramp reading of F_c (no held runs bracket it) are listed, not fitted: " +
                         ramp_only);
  if (!no_error.empty())
    u.warnings.push_back("points without a positive error of nu_cosine are not fitted: " +
                         no_error);
  if (!no_theory.empty())
    u.warnings.push_back("points outside the domain of g (0 < phi < phi_rcp, 0 < eps < 3/4) are not fitted: " +
                         no_theory);
  u.points_used = static_cast<int>(g.size());
  if (g.empty()) {
    u.warnings.push_back("no point to fit: B is not determined");
    return u;
  }
  const ProportionalFit f = fit_proportional(g, nu, err);
  u.B = f.B;
  u.B_err = f.B_err;
  u.chi2 = f.chi2;
  u.chi2_dof = u.points_used > 1 ? f.chi2 / (u.points_used - 1) : Universality::kNaN;
  u.B_err_scaled = u.B_err;
  if (u.chi2_dof > 1) {
    u.B_err_scaled = u.B_err * std::sqrt(u.chi2_dof);
    u.B_err_shown = kBErrScaled;
  }
  if (u.points_used < 2) u.warnings.push_back("B rests on one point: no chi2_dof");
  if (Ls.size() > 1) {
    std::sort(Ls.begin(), Ls.end());
    std::string list;
    for (double x : Ls) list += (list.empty() ? "" : ", ") + number(x);
    u.warnings.push_back("the fitted points mix box sizes L = " + list +
                         " D: B averages over sizes and their finite-size effects; fit one L to compare");
  }
  return u;
}

json to_json(const Universality& u) {
  json points = json::array();
  for (const auto& c : u.points) points.push_back(to_json(c));
  json warnings = json::array();
  for (const auto& w : u.warnings) warnings.push_back(w);
  json doc;
  doc["schema_version"] = kUniversalitySchemaVersion;
  doc["kind"] = kUniversalityKind;
  doc["model"] = u.model;
  doc["L"] = u.L ? num(*u.L) : json(nullptr);
  doc["phi_rcp"] = num(u.phi_rcp);
  doc["points"] = std::move(points);
  doc["B"] = num(u.B);
  doc["B_err"] = num(u.B_err);
  doc["B_err_scaled"] = num(u.B_err_scaled);
  doc["B_err_shown"] = u.B_err_shown;
  doc["chi2"] = num(u.chi2);
  doc["chi2_dof"] = num(u.chi2_dof);
  doc["points_used"] = u.points_used;
  doc["B_paper"] = num(u.B_paper);
  doc["B_paper_err"] = num(u.B_paper_err);
  doc["warnings"] = std::move(warnings);
  return doc;
}

Universality universality_from_json(const json& j) {
  const std::string top;
  jr::expect_integer(j, "schema_version", top, kUniversalitySchemaVersion);
  jr::expect_string(j, "kind", top, kUniversalityKind);
  Universality u;
  u.model = jr::string(j, "model", top);
  if (!jr::member(j, "L", top).is_null()) u.L = jr::number(j, "L", top);
  u.phi_rcp = jr::number(j, "phi_rcp", top);
  const json& points = jr::array(j, "points", top);
  for (std::size_t i = 0; i < points.size(); ++i) {
    try {
      u.points.push_back(critical_force_from_json(points[i]));
    } catch (const ValidationError& e) {
      const std::string at = jr::at(top, "points", i);
      throw ValidationError(e.field() == "(document)" ? at : at + "." + e.field(), e.detail(), e.allowed());
    }
  }
  u.B = jr::number_or_null(j, "B", top);
  u.B_err = jr::number_or_null(j, "B_err", top);
  u.B_err_scaled = jr::number_or_null(j, "B_err_scaled", top);
  u.B_err_shown = jr::string(j, "B_err_shown", top);
  u.chi2 = jr::number_or_null(j, "chi2", top);
  u.chi2_dof = jr::number_or_null(j, "chi2_dof", top);
  u.points_used = jr::integer<int>(j, "points_used", top);
  u.B_paper = jr::number(j, "B_paper", top);
  u.B_paper_err = jr::number(j, "B_paper_err", top);
  u.warnings = jr::strings(j, "warnings", top);
  return u;
}

}  // namespace wetgran::analysis
