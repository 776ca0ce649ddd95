// Shear-band probabilities (GET /v1/shear-bands, analysis::ShearBandsAnswer): the fraction of snapshots
// the uniform-shear filter rejects, per phi and per shear rate, with its uncertainty.
#pragma once

#include <ostream>

#include "wetgran/analysis/answers.h"

namespace wgclient {

// One line per phi (all shear rates), then one per (phi, shear rate); the runs still to come. Without
// points only the title (and the daemon's error) is printed: the command says why it is empty.
void print_bands_table(std::ostream& out, const wetgran::analysis::ShearBandsAnswer& bands);
// phi,eps,L,shear_rate,probability,probability_err,runs,accepted,rejected; shear_rate is empty on
// the per-phi rows (all rates pooled as in the table).
void write_bands_csv(std::ostream& out, const wetgran::analysis::ShearBandsAnswer& bands);

}  // namespace wgclient
