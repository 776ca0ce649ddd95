// Universality: the prefactor B of nu = B g(phi, eps) fitted to the critical forces of many points (wgsim
// fit --universality, GET /v1/universality), described field by field in docs/analysis.md. g is
// theory.h's nu_theory_shape; the fit is a one-parameter weighted least squares of nu_cosine = B g with
// weights 1 / nu_cosine_err^2 over the points of the sustained reading only. B is dimensionless.
#pragma once

#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wetgran/analysis/critical_force.h"
#include "wetgran/analysis/theory.h"

namespace wetgran::analysis {

inline constexpr int kUniversalitySchemaVersion = 2;

// Universality::B_err_shown: which error of B the CLI and the page show.
inline constexpr char kBErrStatistical[] = "statistical";            // chi2_dof <= 1 or undefined
inline constexpr char kBErrScaled[] = "scaled by sqrt(chi2_dof)";    // chi2_dof > 1
inline constexpr char kUniversalityKind[] = "universality";

struct Universality {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string model = "nu_cosine = B g(phi, eps), g = -sqrt(phi/(phi_rcp - phi)) ln(4 eps/3)";
  std::optional<double> L;  // the box size the points were taken at; empty: all sizes
  double phi_rcp = TheoryParams{}.phi_rcp;
  std::vector<CriticalForce> points;    // every point with an F_c (any reading), sorted by L, eps, phi
  double B = kNaN, B_err = kNaN;        // the fit; B_err statistical, not rescaled by chi2_dof
  double B_err_scaled = kNaN;           // B_err sqrt(chi2_dof) when chi2_dof > 1, else B_err
  std::string B_err_shown = kBErrStatistical;  // which of the two B_err_scaled is
  double chi2 = kNaN, chi2_dof = kNaN;  // chi2_dof = chi2 / (points_used - 1); NaN with one point
  int points_used = 0;                  // sustained points with a positive nu_cosine_err and a defined g
  double B_paper = TheoryParams{}.B, B_paper_err = TheoryParams{}.B_err;
  std::vector<std::string> warnings;
};

// Fits B to the sustained points (of box size L when given, else all). Points of the ramp reading, without
// a positive nu_cosine_err, or where g is undefined, are listed but not fitted (a warning names them); a
// fit over several box sizes warns. Never throws for too few points: B is NaN with a warning.
Universality universality(std::span<const CriticalForce> points, std::optional<double> L = std::nullopt,
                          const TheoryParams& theory = {});

// The document's table (wetgran/support/document.h).
const document::Table<Universality>& document_table(document::Tag<Universality>);

nlohmann::json to_json(const Universality& u);
// Reads a universality document; throws wetgran::ValidationError naming the JSON path of a malformed field.
Universality universality_from_json(const nlohmann::json& j);

}  // namespace wetgran::analysis
