// HertzRepulsion: F_r = C_ij delta^alpha for overlap delta = R_i + R_j - r_ij > 0, with
// C_ij = C sqrt(R_i R_j / (R_i + R_j)) (paper Eq. 3; alpha = 3/2 is Hertz, the default:
// docs/engine.md, The model).
// Elastic energy C_ij delta^(alpha+1) / (alpha+1). Two species -> a 2x2 table of C_ij. The force itself is
// evaluated by the pair law (pair_law.h), for one pair and for vectors of pairs.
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

}  // namespace wetgran::engine
