// The results table: a done run's stored result and frame (each a possibly compressed document) and a cosine
// run's digest, written once with the run's change to done (RunRows::complete) and never rewritten; read whole or
// a piece at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace wetgran::server {

class StoreConnection;
struct Completion;
namespace sql {
class Database;
}

// A stored, possibly compressed document.
struct Blob {
  std::string encoding;  // "gzip" or "identity"
  std::string data;
};

// Where a done run's stored result or frame is, to read it in pieces (ResultBlobs::read_piece) rather than whole.
struct BlobRef {
  std::string run_id;
  std::int64_t run_seq = 0;
  bool frame = false;    // the frame column, else the result
  std::string encoding;  // "gzip" or "identity"
  std::int64_t size = 0;  // stored bytes
};

class ResultBlobs {
 public:
  explicit ResultBlobs(StoreConnection& conn) : conn_(conn) {}

  // The stored result (without its frame) of a done run; nullopt when the run is not done.
  std::optional<Blob> result(const std::string& id);
  // The stored frame of a done run; nullopt when the run is not done or kept no frame.
  std::optional<Blob> frame(const std::string& id);
  // The stored result (frame = false) or frame of a done run, without reading it; nullopt when the run is not
  // done or kept no frame.
  std::optional<BlobRef> blob_ref(const std::string& id, bool frame);
  // At most n stored bytes of the blob at offset (fewer at its end), in one short read transaction. Throws
  // std::runtime_error when the run is no longer done or its blob is no longer the one `ref` describes (so a
  // reader never gets bytes of two different blobs), StoreError when SQLite fails.
  std::string read_piece(const BlobRef& ref, std::int64_t offset, std::size_t n);

  // The results row of run `run_seq` from its completion (result, frame, cosine digest), on the writer
  // connection inside the caller's transaction.
  static void write_locked(sql::Database& db, std::int64_t run_seq, const Completion& completion);

 private:
  StoreConnection& conn_;
};

}  // namespace wetgran::server
