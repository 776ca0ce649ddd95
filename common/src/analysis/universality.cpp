#include "wetgran/analysis/universality.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <tuple>

#include "analysis/text.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

using nlohmann::json;
using text::number;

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

const document::Table<Universality>& document_table(document::Tag<Universality>) {
  using document::field;
  using document::Null;
  using U = Universality;
  const std::string nu = units::kRuptureRateUnit;
  static const document::Table<U> t{
      "Universality",
      "universality document (docs/analysis.md): the fit of B in nu_cosine = B g(phi, eps)",
      {document::constant<U>("schema_version", kUniversalitySchemaVersion, "version of this document's form"),
       document::constant<U>("kind", kUniversalityKind, "the document's kind"),
       field("model", &U::model, "", "what was fitted"),
       field("L", &U::L, units::kLengthUnit, "the box size the points were taken at; null: all sizes", Null::Allowed),
       field("phi_rcp", &U::phi_rcp, "", "phi_rcp of g"),
       field("points", &U::points, "", "the critical forces of every point with an F_c (any reading), by L, eps, phi"),
       field("B", &U::B, "", "the fitted prefactor; null without a point to fit", Null::Allowed),
       field("B_err", &U::B_err, "", "statistical error of B (not rescaled)", Null::Allowed),
       field("B_err_scaled", &U::B_err_scaled, "",
             "B_err sqrt(chi2_dof) when chi2_dof > 1, else B_err: the error the CLI and the page show", Null::Allowed),
       document::choice("B_err_shown", &U::B_err_shown, {kBErrStatistical, kBErrScaled}, "which error B_err_scaled is"),
       field("chi2", &U::chi2, "", "weighted residual sum", Null::Allowed),
       field("chi2_dof", &U::chi2_dof, "", "chi2 / (points_used - 1); null with one point", Null::Allowed),
       field("points_used", &U::points_used, "", "sustained points fitted"),
       field("B_paper", &U::B_paper, "", "the paper's B"),
       field("B_paper_err", &U::B_paper_err, "", "its error"),
       field("warnings", &U::warnings, "", "points left out of the fit and why; several L; too few points")}};
  return t;
}

json to_json(const Universality& u) { return document::write(u); }

Universality universality_from_json(const json& j) { return document::read<Universality>(j); }

}  // namespace wetgran::analysis
