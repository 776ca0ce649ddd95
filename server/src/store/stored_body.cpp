#include "store/stored_body.h"

#include <memory>
#include <stdexcept>

#include "wetgran/support/gzip.h"

namespace wetgran::server {
namespace {

// Sends the stored bytes as they are.
class RawPieces {
 public:
  RawPieces(Store& store, BlobRef ref) : store_(store), ref_(std::move(ref)) {}
  bool next(std::string& piece) {
    if (offset_ >= ref_.size) return false;
    piece = store_.blobs().read_piece(ref_, offset_, kStoredPieceBytes);
    if (piece.empty()) throw std::runtime_error("the stored document ended early");
    offset_ += static_cast<std::int64_t>(piece.size());
    return true;
  }

 private:
  Store& store_;
  BlobRef ref_;
  std::int64_t offset_ = 0;
};

// Decompresses the stored gzip document as it is read: each piece is up to kStoredPieceBytes of JSON text.
class InflatedPieces {
 public:
  InflatedPieces(Store& store, BlobRef ref) : store_(store), ref_(std::move(ref)) {}
  bool next(std::string& piece) {
    if (inflater_.finished()) return false;
    while (piece.size() < kStoredPieceBytes && !inflater_.finished()) {
      if (rest_.empty()) {
        if (offset_ >= ref_.size) throw std::runtime_error("the stored gzip document is truncated");
        input_ = store_.blobs().read_piece(ref_, offset_, kStoredPieceBytes / 4);
        if (input_.empty()) throw std::runtime_error("the stored document ended early");
        offset_ += static_cast<std::int64_t>(input_.size());
        rest_ = input_;
      }
      inflater_.inflate(rest_, piece, kStoredPieceBytes);
    }
    if (inflater_.finished() && offset_ < ref_.size) throw std::runtime_error("data after the stored gzip document");
    return !piece.empty() || !inflater_.finished();
  }

 private:
  Store& store_;
  BlobRef ref_;
  std::int64_t offset_ = 0;
  GzipInflater inflater_;
  std::string input_;      // the compressed piece last read
  std::string_view rest_;  // its part not yet decompressed
};

}  // namespace

HttpResponse stored_body_response(Store& store, const BlobRef& ref, bool send_gzip) {
  HttpResponse r;
  r.content_type = "application/json";
  r.set("Vary", "Accept-Encoding");
  if (ref.encoding == "gzip" && send_gzip) {
    r.set("Content-Encoding", "gzip");
  } else if (ref.encoding == "gzip") {
    const auto trailer = ref.size >= 4 ? store.blobs().read_piece(ref, ref.size - 4, 4) : std::string();
    const auto size = gzip_declared_size(trailer);
    if (!size) throw std::runtime_error("the stored result of run " + ref.run_id + " is not a gzip document");
    r.stream_length = *size;
    auto pieces = std::make_shared<InflatedPieces>(store, ref);
    r.stream = [pieces](std::string& piece) { return pieces->next(piece); };
    return r;
  } else if (ref.encoding != "identity") {
    throw std::runtime_error("run " + ref.run_id + " has a stored document of unknown encoding '" + ref.encoding + "'");
  }
  r.stream_length = static_cast<std::uint64_t>(ref.size);
  auto pieces = std::make_shared<RawPieces>(store, ref);
  r.stream = [pieces](std::string& piece) { return pieces->next(piece); };
  return r;
}

}  // namespace wetgran::server
