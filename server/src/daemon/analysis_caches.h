// The caches behind /v1/fits and /v1/shear-bands: parsed digests per (filter, eps, L, run filters) slice and the
// analysis documents computed from them, valid while no run of the slice becomes done.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/generation_cache.h"
#include "wetgran/analysis.h"

namespace wetgran::server {

using DigestsByPhi = std::map<double, std::vector<analysis::RunDigest>>;

// The digests of the runs an analysis of a slice takes (run_selection.h), and per phi how many done runs a
// continuation superseded.
struct SliceDigests {
  DigestsByPhi by_phi;
  std::map<double, int> superseded;
};

struct AnalysisCaches {
  GenerationCache<SliceDigests> digests{64};
  GenerationCache<nlohmann::json> documents{1024};
};

}  // namespace wetgran::server
