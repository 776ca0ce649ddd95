// The shear runs of a point read beside another protocol's runs (the cosine runs' nu_shear, the stress flow
// curve's rate-controlled fit): the done shear runs at (phi, eps, L) that the run selection takes
// (run_selection.h), as their stored digests under the default analysis options. Of the other protocol's
// run-parameter filters, those a shear run has too (C, alpha, integrator, ...) select the shear runs as well,
// so that both are taken at the same model; the others (force_amplitude, stress, ...) and the sweep and study
// filters do not.
#pragma once

#include <vector>

#include "store/store.h"
#include "wetgran/analysis/aggregate.h"
#include "wetgran/analysis/digest.h"

namespace wetgran::server {

std::vector<analysis::RunDigest> shear_digests_beside(Store& store, const analysis::PointKey& key,
                                                      const RunFilter& other);

}  // namespace wetgran::server
