// The fine velocity profile (run parameter fine_stripes) and the shape of a cosine run's flow.
//
// The critical force F_c = 8 eps nu / L assumes that the flow of the cosine protocol is itself a cosine,
// v_y(x) = V cos(2 pi x / L), so that <|dv_y/dx|> = 4 |V| / L (docs/engine.md, Protocols). flow_shape
// measures that assumption on the snapshots' fine profiles: the mean profile over the snapshots, the share
// of its variance in the first Fourier mode, and <|dv_y/dx|> taken from it directly, beside the value the
// cosine assumption gives and the rupture rate per disk per unit of that measured gradient.
#pragma once

#include <vector>

#include "engine/particles.h"
#include "wetgran/run/run_result.h"

namespace wetgran::engine {

// Centre-of-mass v_y of the disks in each of `stripes` stripes of width L/stripes along x (positions in
// [0, L)); NaN for a stripe without a disk.
std::vector<double> fine_velocity_profile(const Particles& p, double L, int stripes);

// Over the snapshots whose fine profile has a disk in every stripe (none: snapshots 0, no numbers):
//   profile_k        the mean of v_y,k;
//   first_mode_fraction = (n/2)(a_1^2 + b_1^2) / sum_k (profile_k - mean)^2, a_1, b_1 the coefficients of
//                    cos and sin(2 pi x_k / L) at the stripe centres x_k = (k + 1/2) L / n (1 for a cosine);
//   mean_abs_gradient = sum_k |profile_{k+1} - profile_k| / L, periodic (a sampled cosine gives
//                    4 |V| cos(pi/n) / L: 1.2 % low at n = 20);
//   mean_abs_gradient_cosine = 4 |V_mean| / L;
//   nu_flow_gradient = rupture_rate / (N mean_abs_gradient), beside the summary's nu_flow, which uses the
//                    cosine value.
RunResult::Summary::FlowShape flow_shape(const std::vector<Snapshot>& snapshots, double L, double V_mean,
                                         double rupture_rate, int N);

}  // namespace wetgran::engine
