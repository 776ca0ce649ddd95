#include "store/result_blobs.h"

#include <stdexcept>

#include "store/completion.h"
#include "store/run_record.h"
#include "store/sqlite.h"
#include "store/store_connection.h"

namespace wetgran::server {
namespace {

std::optional<Blob> read_blob(sql::Database& db, const std::string& id, bool frame) {
  auto st = db.prepare(frame ? "SELECT x.frame_encoding AS encoding, x.frame AS body FROM results x "
                               "JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = ?"
                             : "SELECT x.encoding AS encoding, x.body AS body FROM results x "
                               "JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = ?");
  st->bind(1, id).bind(2, to_string(RunState::Done));
  if (!st->step()) return std::nullopt;
  const sql::Row row(*st);
  if (row.is_null("body")) return std::nullopt;
  Blob b;
  b.encoding = row.text("encoding");
  auto bytes = row.blob("body");
  b.data.assign(bytes.begin(), bytes.end());
  return b;
}

}  // namespace

std::optional<Blob> ResultBlobs::result(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) { return read_blob(db, id, false); });
}

std::optional<Blob> ResultBlobs::frame(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) { return read_blob(db, id, true); });
}

std::optional<BlobRef> ResultBlobs::blob_ref(const std::string& id, bool frame) {
  return conn_.with_reader([&](sql::Database& db) -> std::optional<BlobRef> {
    auto st = db.prepare(frame ? "SELECT r.seq AS seq, x.frame_encoding AS encoding, length(x.frame) AS size "
                                 "FROM results x JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = ?"
                               : "SELECT r.seq AS seq, x.encoding AS encoding, length(x.body) AS size "
                                 "FROM results x JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = ?");
    st->bind(1, id).bind(2, to_string(RunState::Done));
    if (!st->step()) return std::nullopt;
    const sql::Row row(*st);
    if (row.is_null("size")) return std::nullopt;
    return BlobRef{id, row.integer("seq"), frame, row.text("encoding"), row.integer("size")};
  });
}

std::string ResultBlobs::read_piece(const BlobRef& ref, std::int64_t offset, std::size_t n) {
  return conn_.with_reader([&](sql::Database& db) {
    sql::Transaction tx(db, false);  // the state check and the read see one snapshot
    {
      auto st = db.prepare("SELECT state = ? AS done FROM runs WHERE seq = ? AND id = ?");
      st->bind(1, to_string(RunState::Done)).bind(2, ref.run_seq).bind(3, ref.run_id);
      if (!st->step() || sql::Row(*st).integer("done") == 0)
        throw std::runtime_error("run " + ref.run_id + " is no longer done");
    }
    std::int64_t size = 0;
    std::string piece = db.read_blob_range("results", ref.frame ? "frame" : "body", ref.run_seq, offset, n, size);
    if (size != ref.size)
      throw std::runtime_error("the stored " + std::string(ref.frame ? "frame" : "result") + " of run " +
                               ref.run_id + " changed while it was read");
    tx.commit();
    return piece;
  });
}

void ResultBlobs::write_locked(sql::Database& db, std::int64_t run_seq, const Completion& c) {
  auto st = db.prepare(
      "INSERT OR REPLACE INTO results (run_seq, encoding, body, frame_encoding, frame, cosine_digest) "
      "VALUES (?, ?, ?, ?, ?, ?)");
  st->bind(1, run_seq).bind(2, c.result.encoding).bind_blob(3, c.result.data.data(), c.result.data.size());
  if (c.frame) {
    st->bind(4, c.frame->encoding).bind_blob(5, c.frame->data.data(), c.frame->data.size());
  } else {
    st->bind_null(4).bind_null(5);
  }
  st->bind(6, c.cosine_digest);
  st->run();
}

}  // namespace wetgran::server
