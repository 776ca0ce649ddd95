// CapillaryBridge: Herminghaus' minimal hysteretic model (paper §III.A). A bridge between i and j forms
// when they touch (r_ij <= R_i + R_j), pulls with the constant force F_c along the line of centres while
// it exists (also during overlap), and ruptures when the surface gap exceeds s_c = eps / F_c. Its energy
// is F_c (r_ij - R_i - R_j), so a rupture removes exactly eps. Bridge state belongs to the pair and lives
// in the neighbour list (neighbor_list.h), which carries it over rebuilds and re-sorting.
#pragma once

namespace wetgran::engine {

struct CapillaryBridge {
  double force = 1.0;   // F_c
  double rupture_gap = 0;  // s_c
  double energy(double gap) const { return force * gap; }
};

}  // namespace wetgran::engine
