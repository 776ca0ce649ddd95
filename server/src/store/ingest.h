// Ingest: turns a run's stored result (wetgran/run/stored_result.h: the pieces its worker wrote, the result
// without its frame and the frame, both gzip-compressed, and the analysis digests) into what the store keeps
// for a done run. The daemon takes those pieces as bytes: it never parses a whole result to store it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "store/store.h"
#include "wetgran/run/stored_result.h"

namespace wetgran::server {

// The completion of run `run_id` from its worker's stored bodies (consumed): the digests get the run's id.
Completion make_completion(StoredBodies bodies, const std::string& run_id, double cpu_seconds, double wall_seconds);

// The same from a result document (consumed), made into its stored form here: for results made in this
// process (imports, benchmarks, tests), as the worker makes them.
Completion make_completion(nlohmann::json result, const std::string& run_id, double cpu_seconds, double wall_seconds);

// Decodes a stored blob to its JSON text.
std::string blob_text(const Blob& blob);

}  // namespace wetgran::server
