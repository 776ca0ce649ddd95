// gzip (RFC 1952) compression of the result documents the daemon stores (made by wgsim's worker, which writes
// them compressed, and read by the daemon). Stored gzip bodies can be sent as-is to clients that accept
// Content-Encoding: gzip.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <streambuf>
#include <string>
#include <string_view>

namespace wetgran {

std::string gzip_compress(std::string_view data, int level = 6);
// Throws std::runtime_error on corrupt input.
std::string gzip_decompress(std::string_view data);

// The decompressed size a gzip document declares in its trailer (ISIZE, the size modulo 2^32: exact for
// the documents of this store, which are single gzip members under 4 GiB), from its last 4 bytes; nullopt
// when `trailer` is not 4 bytes.
std::optional<std::uint64_t> gzip_declared_size(std::string_view trailer);

// Decompresses one gzip document fed in pieces, so that neither the whole compressed nor the whole
// decompressed document is in memory at once.
class GzipInflater {
 public:
  GzipInflater();
  ~GzipInflater();
  GzipInflater(const GzipInflater&) = delete;
  GzipInflater& operator=(const GzipInflater&) = delete;

  // Decompresses from `in` (consuming what it uses) and appends to `out` until `out` holds max_out bytes,
  // `in` is used up or the document ends. Throws std::runtime_error on corrupt data or data after its end.
  void inflate(std::string_view& in, std::string& out, std::size_t max_out);
  bool finished() const { return finished_; }  // the document's end (and its checksum) was read

 private:
  struct State;
  std::unique_ptr<State> state_;
  bool finished_ = false;
};

// A stream buffer that gzip-compresses what is written to it into `out` as it comes (std::ostream on it:
// a JSON document is compressed while it is serialised, without its whole text in memory). finish() ends
// the document; without it `out` is incomplete.
class GzipWriter : public std::streambuf {
 public:
  explicit GzipWriter(std::string& out, int level = 6);
  ~GzipWriter() override;
  GzipWriter(const GzipWriter&) = delete;
  GzipWriter& operator=(const GzipWriter&) = delete;
  void finish();

 protected:
  int_type overflow(int_type ch) override;

 private:
  void deflate_buffer(bool finish);
  struct State;
  std::unique_ptr<State> state_;
  std::string& out_;
  char buf_[1 << 14];
  bool finished_ = false;
};

}  // namespace wetgran
