#include "wetgran/support/gzip.h"

#include <stdexcept>

#include <zlib.h>

namespace wetgran {

std::string gzip_compress(std::string_view data, int level) {
  z_stream zs{};
  if (deflateInit2(&zs, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(data.size())) + 32);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  const auto produced = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate failed");
  out.resize(produced);
  return out;
}

std::string gzip_decompress(std::string_view data) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) throw std::runtime_error("inflateInit2 failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buf[1 << 16];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&zs);
      throw std::runtime_error("corrupt gzip data");
    }
    out.append(buf, sizeof buf - zs.avail_out);
    if (rc == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      throw std::runtime_error("truncated gzip data");
    }
  }
  inflateEnd(&zs);
  return out;
}
struct GzipInflater::State {
  z_stream zs{};
};

GzipInflater::GzipInflater() : state_(std::make_unique<State>()) {
  if (inflateInit2(&state_->zs, 15 + 16) != Z_OK) throw std::runtime_error("inflateInit2 failed");
}
GzipInflater::~GzipInflater() { inflateEnd(&state_->zs); }

void GzipInflater::inflate(std::string_view& in, std::string& out, std::size_t max_out) {
  auto& zs = state_->zs;
  while (!finished_ && out.size() < max_out) {
    const std::size_t at = out.size();
    out.resize(max_out);
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    zs.avail_in = static_cast<uInt>(in.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + at);
    zs.avail_out = static_cast<uInt>(max_out - at);
    const int rc = ::inflate(&zs, Z_NO_FLUSH);
    out.resize(max_out - zs.avail_out);
    in.remove_prefix(in.size() - zs.avail_in);
    if (rc == Z_STREAM_END) finished_ = true;
    else if (rc == Z_BUF_ERROR) break;  // no progress possible: it needs more input
    else if (rc != Z_OK) throw std::runtime_error("corrupt gzip data");
  }
  if (finished_ && !in.empty()) throw std::runtime_error("data after the end of the gzip document");
}

struct GzipWriter::State {
  z_stream zs{};
};

GzipWriter::GzipWriter(std::string& out, int level) : state_(std::make_unique<State>()), out_(out) {
  if (deflateInit2(&state_->zs, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  setp(buf_, buf_ + sizeof buf_);
}
GzipWriter::~GzipWriter() { deflateEnd(&state_->zs); }

void GzipWriter::deflate_buffer(bool finish) {
  auto& zs = state_->zs;
  zs.next_in = reinterpret_cast<Bytef*>(pbase());
  zs.avail_in = static_cast<uInt>(pptr() - pbase());
  char chunk[1 << 14];
  int rc = Z_OK;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(chunk);
    zs.avail_out = sizeof chunk;
    rc = deflate(&zs, finish ? Z_FINISH : Z_NO_FLUSH);
    if (rc == Z_STREAM_ERROR) throw std::runtime_error("deflate failed");
    out_.append(chunk, sizeof chunk - zs.avail_out);
  } while (finish ? rc != Z_STREAM_END : zs.avail_out == 0);
  setp(buf_, buf_ + sizeof buf_);
}

GzipWriter::int_type GzipWriter::overflow(int_type ch) {
  if (finished_) return traits_type::eof();
  deflate_buffer(false);
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

void GzipWriter::finish() {
  if (finished_) return;
  deflate_buffer(true);
  finished_ = true;
}

std::optional<std::uint64_t> gzip_declared_size(std::string_view trailer) {
  if (trailer.size() != 4) return std::nullopt;
  std::uint64_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(trailer[static_cast<std::size_t>(i)]);
  return n;
}

}  // namespace wetgran
