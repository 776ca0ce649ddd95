// GET /v1/runs/{id}/result and /frame are sent from the store a piece at a time (stored_body.h): what a
// client receives, with and without Accept-Encoding: gzip, over HTTP/1.1 and 1.0, is the stored document
// byte for byte (or its decompression), with a Content-Length; the piecewise decompression and the store's
// piece reads are checked on their own.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include "wetgran/support/gzip.h"
#include "store/store.h"
#include "store/stored_body.h"
#include "test_support.h"

using namespace wgtest;
using namespace wetgran;
using namespace wetgran::server;

namespace {

// The stored encoding and bytes of a run's result or frame, read from the store file directly.
std::pair<std::string, std::string> stored_blob(const std::string& db, const std::string& id, bool frame) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const char* sql = frame ? "SELECT x.frame_encoding, x.frame FROM results x JOIN runs r ON r.seq = x.run_seq "
                            "WHERE r.id = ?"
                          : "SELECT x.encoding, x.body FROM results x JOIN runs r ON r.seq = x.run_seq WHERE r.id = ?";
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql, -1, &st, nullptr), SQLITE_OK);
  sqlite3_bind_text(st, 1, id.c_str(), -1, SQLITE_TRANSIENT);
  std::pair<std::string, std::string> out;
  if (sqlite3_step(st) == SQLITE_ROW) {
    out.first = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    out.second.assign(static_cast<const char*>(sqlite3_column_blob(st, 1)),
                      static_cast<std::size_t>(sqlite3_column_bytes(st, 1)));
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

std::string text_of(const std::pair<std::string, std::string>& blob) {
  return blob.first == "gzip" ? gzip_decompress(blob.second) : blob.second;
}

// A document of `n` bytes that compresses about as well as a result does.
std::string json_like(std::size_t n) {
  std::string s;
  std::uint64_t x = 88172645463325252ULL;
  while (s.size() < n) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    s += "{\"xy\":" + std::to_string(static_cast<double>(x % 1000003) / 7.0) + "},";
  }
  s.resize(n);
  return s;
}

}  // namespace

TEST(ResultStreaming, ALargeResultIsServedAsStoredWithAndWithoutGzip) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  // 3,000 snapshots with profiles and windows: a result of about 5 MB, many pieces.
  auto run = tiny_run(1);
  run["snapshots"] = 3000;
  auto r = c.post_json("/v1/runs", run);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  ASSERT_EQ(wait_state(c, id, {"done", "failed"})["state"], "done");

  const auto stored = stored_blob(d.db(), id, false);
  const std::string text = text_of(stored);
  ASSERT_GT(text.size(), 4 * kStoredPieceBytes);
  if (stored.first == "gzip") {
    ASSERT_GT(stored.second.size(), 2 * kStoredPieceBytes / 4);
  }

  const auto plain = c.get("/v1/runs/" + id + "/result");
  ASSERT_EQ(plain.status, 200);
  EXPECT_EQ(plain.header("content-encoding"), "");
  EXPECT_EQ(plain.header("content-length"), std::to_string(text.size()));
  EXPECT_TRUE(plain.body == text) << "served " << plain.body.size() << " B, stored text " << text.size() << " B";
  EXPECT_EQ(plain.json()["snapshots"].size(), 3000u);

  const auto gz = c.request("GET", "/v1/runs/" + id + "/result", {}, {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(gz.status, 200);
  EXPECT_EQ(gz.header("content-length"), std::to_string(stored.second.size()));
  EXPECT_TRUE(gz.body == stored.second) << "served " << gz.body.size() << " B, stored " << stored.second.size() << " B";
  if (stored.first == "gzip") {
    EXPECT_EQ(gz.header("content-encoding"), "gzip");
  }

  const auto frame = stored_blob(d.db(), id, true);
  const auto fr = c.get("/v1/runs/" + id + "/frame");
  ASSERT_EQ(fr.status, 200);
  EXPECT_TRUE(fr.body == text_of(frame));

  // HTTP/1.0, which has no chunked coding: the whole body after the header, then the connection closes.
  const std::string raw = c.raw("GET /v1/runs/" + id + "/result HTTP/1.0\r\n\r\n");
  const auto at = raw.find("\r\n\r\n");
  ASSERT_NE(at, std::string::npos) << raw.substr(0, 200);
  EXPECT_EQ(raw.substr(0, 15), "HTTP/1.0 200 OK");
  EXPECT_TRUE(raw.substr(at + 4) == text) << "HTTP/1.0 body of " << raw.size() - at - 4 << " B";
}

TEST(ResultStreaming, PiecewiseInflationEqualsWholeDecompressionAndRefusesDamage) {
  const std::string text = json_like(3 * 1000 * 1000 + 17);
  std::string gz;
  {
    GzipWriter w(gz);
    std::ostream os(&w);
    for (std::size_t at = 0; at < text.size(); at += 9999) os.write(text.data() + at, static_cast<std::streamsize>(
                                                                                          std::min<std::size_t>(9999, text.size() - at)));
    w.finish();
  }
  ASSERT_EQ(gzip_decompress(gz), text);
  EXPECT_EQ(gzip_declared_size(std::string_view(gz).substr(gz.size() - 4)), text.size());
  // Fed in pieces of 1,000 bytes, taken out in pieces of at most 64 KiB.
  GzipInflater inf;
  std::string out, piece;
  for (std::size_t at = 0; at < gz.size() && !inf.finished(); at += 1000) {
    std::string_view in = std::string_view(gz).substr(at, 1000);
    while (!in.empty() || (!inf.finished() && at + 1000 >= gz.size())) {
      piece.clear();
      inf.inflate(in, piece, 64 * 1024);
      EXPECT_LE(piece.size(), 64u * 1024);
      out += piece;
      if (piece.empty()) break;
    }
  }
  EXPECT_TRUE(inf.finished());
  EXPECT_TRUE(out == text);
  // A damaged document, and bytes after its end, are errors, never silently passed on.
  std::string bad = gz;
  bad[bad.size() / 2] ^= 0x55;
  bad[bad.size() / 2 + 1] ^= 0x55;
  EXPECT_THROW(
      {
        GzipInflater i;
        std::string_view in = bad;
        std::string o;
        while (!i.finished()) {
          o.clear();
          i.inflate(in, o, 1 << 20);
          if (o.empty() && in.empty()) break;
        }
        if (!i.finished()) throw std::runtime_error("truncated");
      },
      std::runtime_error);
  EXPECT_THROW(
      {
        GzipInflater i;
        const std::string more = gz + "x";
        std::string_view in = more;
        std::string o;
        while (!in.empty()) i.inflate(in, o, 8 << 20);
      },
      std::runtime_error);
}

TEST(ResultStreaming, StorePiecesAreReadOnlyFromTheBlobTheReferenceNames) {
  TempDir dir;
  Store s(dir.file("s.db"));
  const auto spec = wetgran::run_spec_from_json(tiny_run(1));
  Completion c;
  const std::string body = json_like(1 << 20);
  c.result = Blob{"identity", body};
  ASSERT_TRUE(s.runs().import_done(spec, 0, c, 0));
  const auto id = s.runs().list_runs({}, 0, 10).at(0).id;
  auto ref = s.blobs().blob_ref(id, false);
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->size, static_cast<std::int64_t>(body.size()));
  EXPECT_FALSE(s.blobs().blob_ref(id, true));  // no frame kept
  std::string read;
  for (std::int64_t at = 0; at < ref->size; at += 100000) read += s.blobs().read_piece(*ref, at, 100000);
  EXPECT_TRUE(read == body);
  EXPECT_EQ(s.blobs().read_piece(*ref, ref->size, 10), "");
  // A reference that no longer describes the stored blob (another size, another run) reads nothing.
  auto other = *ref;
  other.size += 1;
  EXPECT_THROW(s.blobs().read_piece(other, 0, 10), std::runtime_error);
  other = *ref;
  other.run_id = "0000000000000000";
  EXPECT_THROW(s.blobs().read_piece(other, 0, 10), std::runtime_error);
}
