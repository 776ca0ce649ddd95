#include "ingest.h"

#include <ostream>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdexcept>

#include "compress.h"
#include "log.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run_spec.h"

namespace wetgran::server {
namespace {

// The protocol a result was run with: its params' protocol, the table's default (shear) in results of
// engines before protocols existed.
Protocol result_protocol(const nlohmann::json& result) {
  const auto params = result.find("params");
  if (params == result.end() || !params->is_object()) return Protocol::Shear;
  return protocol_from_string(run_parameter("protocol").take(*params).get<std::string>());
}

}  // namespace

analysis::FilterOptions variant_filter(int variant) {
  analysis::FilterOptions f;
  f.mode = (variant & 2) ? analysis::FilterMode::Amplitude : analysis::FilterMode::Local;
  f.use_window = (variant & 1) != 0;
  return f;
}

Completion make_completion(nlohmann::json result, const std::string& run_id, double cpu_seconds, double wall_seconds) {
  Completion c;
  c.cpu_seconds = cpu_seconds;
  c.wall_seconds = wall_seconds;
  // The shear digests feed the flow-curve fits and shear bands, which are of shear runs only.
  const bool shear = result_protocol(result) == Protocol::Shear;
  for (int v = 0; shear && v < kDigestVariants; ++v) {
    try {
      const auto digest = analysis::digest_run(result, variant_filter(v), run_id);
      c.digests[static_cast<std::size_t>(v)] = analysis::to_json(digest).dump();
    } catch (const std::exception& e) {
      Log::debug("run " + run_id + ": no digest for variant " + std::to_string(v) + ": " + e.what());
    }
  }
  // The cosine digest feeds the critical-force analysis (GET /v1/critical-forces, /v1/universality). A
  // result it cannot read (e.g. one that failed) is stored without one and left out of that analysis.
  if (!shear) {
    try {
      c.cosine_digest = analysis::to_json(analysis::cosine_digest_from_result(result, run_id)).dump();
    } catch (const std::exception& e) {
      Log::warn("run " + run_id + ": no cosine digest: " + e.what());
    }
  }
  // Serialised straight into the compressor: the text (as dump() writes it) is never whole in memory.
  auto encode = [](const nlohmann::json& j) {
    if (!gzip_available()) return Blob{"identity", j.dump()};
    Blob b{"gzip", {}};
    GzipWriter gz(b.data);
    std::ostream os(&gz);
    os << j;
    if (!os) throw std::runtime_error("the result could not be compressed");
    gz.finish();
    return b;
  };
  if (auto it = result.find("frame"); it != result.end()) {
    c.frame = encode(*it);
    result.erase(it);
  }
  c.result = encode(result);
  // The parsed document takes several times its text's size in small allocations; once it is freed, the
  // allocator is asked to give those pages back, so the daemon's RSS falls back after each ingest.
  result = nlohmann::json();
#ifdef __GLIBC__
  malloc_trim(0);
#endif
  return c;
}

std::string blob_text(const Blob& blob) {
  if (blob.encoding == "gzip") return gzip_decompress(blob.data);
  return blob.data;
}

}  // namespace wetgran::server
