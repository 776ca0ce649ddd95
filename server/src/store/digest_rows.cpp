#include "store/digest_rows.h"

#include "store/run_record.h"
#include "store/sqlite.h"
#include "store/store_connection.h"

namespace wetgran::server {

std::vector<DigestRow> DigestRows::digests(int variant, double eps, double L, std::optional<double> phi) {
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(phi ? "SELECT d.phi AS phi, d.body AS body, r.id AS id FROM digests d "
                               "JOIN runs r ON r.seq = d.run_seq WHERE d.variant = ? AND d.eps = ? AND d.L = ? "
                               "AND d.phi = ? ORDER BY d.phi, d.shear_rate, d.run_seq"
                             : "SELECT d.phi AS phi, d.body AS body, r.id AS id FROM digests d "
                               "JOIN runs r ON r.seq = d.run_seq WHERE d.variant = ? AND d.eps = ? AND d.L = ? "
                               "ORDER BY d.phi, d.shear_rate, d.run_seq");
    st->bind(1, variant).bind(2, eps).bind(3, L);
    if (phi) st->bind(4, *phi);
    std::vector<DigestRow> out;
    while (st->step()) {
      const sql::Row row(*st);
      out.push_back({row.real("phi"), row.text("body"), row.text("id")});
    }
    return out;
  });
}

std::vector<CosineDigestRow> DigestRows::cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                                        std::optional<double> L) {
  // The WHERE clause is chosen from fixed fragments; every value is a bound parameter.
  std::string sqltext =
      "SELECT r.id AS id, r.phi AS phi, r.eps AS eps, r.L AS L, x.cosine_digest AS digest FROM runs r "
      "JOIN results x ON x.run_seq = r.seq WHERE r.protocol = ?4 AND r.state = ?5 AND x.cosine_digest IS NOT NULL";
  if (phi) sqltext += " AND r.phi = ?1";
  if (eps) sqltext += " AND r.eps = ?2";
  if (L) sqltext += " AND r.L = ?3";
  sqltext += " ORDER BY r.eps, r.L, r.phi, r.seq";
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    if (phi) st->bind(1, *phi);
    if (eps) st->bind(2, *eps);
    if (L) st->bind(3, *L);
    st->bind(4, to_string(Protocol::Cosine)).bind(5, to_string(RunState::Done));
    std::vector<CosineDigestRow> out;
    while (st->step()) {
      const sql::Row row(*st);
      out.push_back({row.text("id"), row.real("phi"), row.real("eps"), row.real("L"), row.text("digest")});
    }
    return out;
  });
}

void DigestRows::write_locked(sql::Database& db, std::int64_t run_seq, const DigestPoint& p,
                              const std::array<std::optional<std::string>, kDigestVariants>& digests) {
  for (int v = 0; v < kDigestVariants; ++v) {
    const auto& body = digests[static_cast<std::size_t>(v)];
    if (!body) continue;
    auto st = db.prepare(
        "INSERT OR REPLACE INTO digests (variant, eps, L, phi, shear_rate, run_seq, body) VALUES (?, ?, ?, ?, ?, ?, ?)");
    st->bind(1, v).bind(2, p.eps).bind(3, p.L).bind(4, p.phi).bind(5, p.shear_rate).bind(6, run_seq).bind(7, *body);
    st->run();
  }
}

void DigestRows::bump_slice(double eps, double L) {
  std::lock_guard<std::mutex> g(generation_mu_);
  slice_generation_[{eps, L}] = ++generation_counter_;
}

std::uint64_t DigestRows::slice_generation(double eps, double L) const {
  std::lock_guard<std::mutex> g(generation_mu_);
  auto it = slice_generation_.find({eps, L});
  return it == slice_generation_.end() ? 0 : it->second;
}

}  // namespace wetgran::server
