// The caches behind /v1/fits and /v1/shear-bands: parsed digests per (filter, eps, L) slice and the
// analysis documents computed from them, valid while no run of the slice becomes done.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "generation_cache.h"
#include "wetgran/analysis.h"

namespace wetgran::server {

using DigestsByPhi = std::map<double, std::vector<analysis::RunDigest>>;

struct AnalysisCaches {
  GenerationCache<DigestsByPhi> digests{64};
  GenerationCache<nlohmann::json> documents{1024};
};

}  // namespace wetgran::server
