// The capillary bridges' share of the pair virial: sum over bridged pairs of r_ij,a F_ij,b with the
// bridge's constant pull F_ij = -F_c e_ij (capillary_bridge.h). Read after a force pass, the list's bridge
// flags are the pass's own (ruptures cleared, formations set), so this is exactly the bridges' part of that
// pass's contact virial, up to the difference between the positions the pass saw and the current ones
// (Gear5's predicted against corrected positions: O(dt^2)). The repulsive part is the contact virial minus
// this. Computed only when a snapshot is taken; the pair loop does not split its sums.
#pragma once

#include <cmath>

#include "engine/capillary_bridge.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/particles.h"

namespace wetgran::engine {

struct Virial {  // sum r_a F_b over pairs, pressure-like (units.h), F_c D
  double xx = 0, xy = 0, yy = 0;
};

inline Virial bridge_virial(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl,
                            const CapillaryBridge& bridge) {
  Virial w;
  for (std::size_t k = 0; k < nl.bridged.size(); ++k) {
    if (!nl.bridged[k]) continue;
    const int i = nl.owner[k], j = nl.partner[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    box.min_image(dx, dy);
    const double r = std::sqrt(dx * dx + dy * dy);
    if (r == 0.0) continue;  // coincident centres: no line of centres, no direction to pull along
    const double f_over_r = -bridge.force / r;
    w.xx += f_over_r * dx * dx;
    w.xy += f_over_r * dx * dy;
    w.yy += f_over_r * dy * dy;
  }
  return w;
}

}  // namespace wetgran::engine
