// HertzRepulsion: F_r = C_ij delta^alpha for overlap delta = R_i + R_j - r_ij > 0, with
// C_ij = C sqrt(R_i R_j / (R_i + R_j)) (paper Eq. 3; alpha = 3/2 is Hertz, the default:
// docs/engine.md, The model).
// Elastic energy C_ij delta^(alpha+1) / (alpha+1). Two species -> a 2x2 table of C_ij.
#pragma once

#include <cmath>

#include "engine/particles.h"

namespace wetgran::engine {

struct HertzRepulsion {
  double alpha = 1.5;
  double c[2][2] = {{0, 0}, {0, 0}};  // C_ij by species

  HertzRepulsion(double C, double alpha_, double r_small, double r_large) : alpha(alpha_) {
    const double r[2] = {r_small, r_large};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) c[a][b] = C * std::sqrt(r[a] * r[b] / (r[a] + r[b]));
  }
  double energy(double cij, double delta) const { return cij * std::pow(delta, alpha + 1.0) / (alpha + 1.0); }
};

// The force's delta^alpha, with the Hertz exponent on a fast path (sqrt instead of pow): the policy is
// a template parameter of the pair loop so the branch is resolved at compile time.
struct PowHertz {
  static double force(double cij, double delta, double) { return cij * delta * std::sqrt(delta); }
};
struct PowLinear {  // alpha = 1: the harmonic repulsion of the FIRE packing
  static double force(double cij, double delta, double) { return cij * delta; }
};
struct PowGeneral {
  static double force(double cij, double delta, double alpha) { return cij * std::pow(delta, alpha); }
};

}  // namespace wetgran::engine
