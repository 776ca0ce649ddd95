// Shear-band probability (docs/analysis.md; paper Fig. 5b): the fraction of snapshots the uniform-shear filter
// rejects, per shear rate and per (phi, eps, L). Per rate its uncertainty is the standard error across runs
// of each run's rejected fraction — a shear band persists once formed, so a run's snapshots are one sample;
// per point the rates weigh equally (band_probability, aggregate.h).
#pragma once

#include <vector>

#include "wetgran/analysis/digest.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/analysis/shear_band_result.h"

namespace wetgran::analysis {

// Shear-band probability per (phi, eps, L) and per shear rate, for any mix of points (GET /v1/shear-bands
// passes all phi at one eps and L); to_json(ShearBands) is the document. Per point only the runs of its most
// common set of protocol options count, unless `mix_options` (option_sets.h). Throws std::invalid_argument
// when a digest was made with another filter than opt.
ShearBands shear_bands(const std::vector<RunDigest>& runs, const FilterOptions& opt, bool mix_options = false);

}  // namespace wetgran::analysis
