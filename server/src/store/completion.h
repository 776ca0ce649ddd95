// Completion: everything the store writes when a run becomes done (RunRows::complete), across the runs,
// results and digests tables in one transaction.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "store/result_blobs.h"
#include "wetgran/run/stored_result.h"

namespace wetgran::server {

// Digest variants stored per done run (wetgran/run/stored_result.h).
using wetgran::kDigestVariants;
using wetgran::digest_variant;

struct Completion {
  Blob result;                 // result JSON without its frame
  std::optional<Blob> frame;   // the frame JSON, if the run kept one
  double cpu_seconds = 0, wall_seconds = 0;
  std::array<std::optional<std::string>, kDigestVariants> digests;  // digest JSON per variant (shear runs)
  std::optional<std::string> cosine_digest;                          // the digest JSON of a cosine run
  std::optional<std::string> note;  // the result's checkpoint_note: the run's record shows it (RunRow::note)
};

}  // namespace wetgran::server
