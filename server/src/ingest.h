// Ingest: turns an engine result into what the store keeps for a done run: the result without its
// frame, the frame on its own, both gzip-compressed, and for a shear run the analysis digests for every
// served filter variant (local/amplitude x instantaneous/window at the default threshold), computed once
// here. A cosine run gets no shear digests but its digest of the critical-force analysis
// (Completion::cosine_digest).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "store.h"
#include "wetgran/analysis.h"

namespace wetgran::server {

// `result` is consumed (its frame is moved out).
Completion make_completion(nlohmann::json result, const std::string& run_id, double cpu_seconds, double wall_seconds);

// The filter options of a stored digest variant.
analysis::FilterOptions variant_filter(int variant);

// Decodes a stored blob to its JSON text.
std::string blob_text(const Blob& blob);

}  // namespace wetgran::server
