#include "store/ingest.h"

#include <stdexcept>

#include "daemon/log.h"
#include "wetgran/support/gzip.h"

namespace wetgran::server {

Completion make_completion(StoredBodies b, const std::string& run_id, double cpu_seconds, double wall_seconds) {
  Completion c;
  c.cpu_seconds = cpu_seconds;
  c.wall_seconds = wall_seconds;
  for (std::size_t v = 0; v < c.digests.size(); ++v) {
    if (b.digests[v]) c.digests[v] = with_run_id(*b.digests[v], run_id);
    if (b.digest_errors[v])
      Log::debug("run " + run_id + ": no digest for variant " + std::to_string(v) + ": " + *b.digest_errors[v]);
  }
  // A cosine result the digest cannot read is stored without one and left out of the critical-force analysis.
  if (b.cosine_digest) c.cosine_digest = with_run_id(*b.cosine_digest, run_id);
  if (b.cosine_digest_error) Log::warn("run " + run_id + ": no cosine digest: " + *b.cosine_digest_error);
  c.result = Blob{"gzip", std::move(b.result_gzip)};
  if (b.frame_gzip) c.frame = Blob{"gzip", std::move(*b.frame_gzip)};
  return c;
}

Completion make_completion(nlohmann::json result, const std::string& run_id, double cpu_seconds, double wall_seconds) {
  StoredResult stored = make_stored_result(std::move(result));
  if (!stored.bodies) throw std::invalid_argument("run " + run_id + ": only an ok result is stored as done");
  return make_completion(std::move(*stored.bodies), run_id, cpu_seconds, wall_seconds);
}

std::string blob_text(const Blob& blob) {
  if (blob.encoding == "gzip") return gzip_decompress(blob.data);
  return blob.data;
}

}  // namespace wetgran::server
