#include "ingest.h"

#include "compress.h"
#include "log.h"

namespace wetgran::server {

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
  for (int v = 0; v < kDigestVariants; ++v) {
    try {
      const auto digest = analysis::digest_run(result, variant_filter(v), run_id);
      c.digests[static_cast<std::size_t>(v)] = analysis::to_json(digest).dump();
    } catch (const std::exception& e) {
      Log::debug("run " + run_id + ": no digest for variant " + std::to_string(v) + ": " + e.what());
    }
  }
  auto encode = [](const nlohmann::json& j) {
    return gzip_available() ? Blob{"gzip", gzip_compress(j.dump())} : Blob{"identity", j.dump()};
  };
  if (auto it = result.find("frame"); it != result.end()) {
    c.frame = encode(*it);
    result.erase(it);
  }
  c.result = encode(result);
  return c;
}

std::string blob_text(const Blob& blob) {
  if (blob.encoding == "gzip") return gzip_decompress(blob.data);
  return blob.data;
}

}  // namespace wetgran::server
