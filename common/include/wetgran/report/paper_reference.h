// The paper's reference numbers (Rahbari, Brinkmann, Vollmer, PRE 91, 062201, Fig. 4; docs/validation.md)
// for the one point it quotes fits at: phi = 0.78, eps = 0.05, L = 20.
#pragma once

#include <optional>
#include <string>

namespace wetgran::report {

struct PaperFit {
  double a, b;  // sigma = a + b gd^2 (units.h: a in kStressUnit, b in kQuadraticCoefficientUnit)
};

struct PaperReference {
  PaperFit xx, yy, xy;
  double nu_theory;     // ~1.95
  double sigma_a_pred;  // n_a nu eps ~ 0.094
};

// The reference at (phi, eps, L), if the paper quotes one there.
std::optional<PaperReference> paper_reference(double phi, double eps, double L);
std::optional<PaperFit> paper_component(const PaperReference& r, const std::string& component);

}  // namespace wetgran::report
