#include "store/sweep_rows.h"

#include <algorithm>

#include "daemon/clock.h"
#include "store/run_columns.h"
#include "store/sqlite.h"
#include "store/store_connection.h"
#include "store/stored_enum.h"

namespace wetgran::server {

std::optional<SweepRow> SweepRows::get_sweep_on(sql::Database& db, const std::string& where_id,
                                                std::int64_t where_seq) {
  auto st = db.prepare(
      "SELECT seq, id, request, created_at, idempotency_key FROM sweeps WHERE id = ? OR seq = ?");
  st->bind(1, where_id).bind(2, where_seq);
  if (!st->step()) return std::nullopt;
  const sql::Row row(*st);
  SweepRow s;
  s.seq = row.integer("seq");
  s.id = row.text("id");
  s.request = nlohmann::json::parse(row.text("request"));
  s.created_at = row.real("created_at");
  s.idempotency_key = row.opt_text("idempotency_key");
  auto c = db.prepare(
      "SELECT r.state AS state, count(*) AS n FROM sweep_runs sr JOIN runs r ON r.seq = sr.run_seq "
      "WHERE sr.sweep_seq = ? GROUP BY r.state");
  c->bind(1, s.seq);
  for (const auto& name : kRunStateNames.names()) s.counts[name] = 0;
  while (c->step()) {
    const sql::Row count(*c);
    const int n = static_cast<int>(count.integer("n"));
    s.counts[counted_state(count, "of sweep " + s.id)] = n;
    s.total += n;
  }
  return s;
}

std::optional<SweepRow> SweepRows::get_sweep(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) { return get_sweep_on(db, id, -1); });
}

std::vector<SweepRow> SweepRows::list_sweeps(std::int64_t after_seq, int limit) {
  return conn_.with_reader([&](sql::Database& db) {
    std::vector<std::int64_t> seqs;
    {
      auto st = db.prepare("SELECT seq FROM sweeps WHERE seq > ? ORDER BY seq LIMIT ?");
      st->bind(1, after_seq).bind(2, limit);
      while (st->step()) seqs.push_back(sql::Row(*st).integer("seq"));
    }
    std::vector<SweepRow> out;
    for (auto seq : seqs)
      if (auto s = get_sweep_on(db, std::string(), seq)) out.push_back(std::move(*s));
    return out;
  });
}

SweepOutcome SweepRows::create_sweep(const SweepRequest& req) {
  return conn_.with_writer([&](sql::Database& db) { return create_sweep_locked(db, req); });
}

SweepOutcome SweepRows::create_sweep_locked(sql::Database& db, const SweepRequest& req) {
  sql::Transaction tx(db);
  SweepOutcome out;
  if (req.idempotency_key) {
    auto st = db.prepare("SELECT seq, request_hash FROM sweeps WHERE idempotency_key = ?");
    st->bind(1, *req.idempotency_key);
    if (st->step()) {
      const sql::Row row(*st);
      const auto seq = row.integer("seq");
      const bool same = row.text("request_hash") == req.request_hash;
      out.status = same ? SweepStatus::Replayed : SweepStatus::KeyReused;
      out.sweep = *get_sweep_on(db, std::string(), seq);
      if (same) {
        auto rs = db.prepare(std::string(kRunColumns) +
                             "JOIN sweep_runs x ON x.run_seq = r.seq WHERE x.sweep_seq = ? ORDER BY x.position");
        rs->bind(1, seq);
        while (rs->step()) out.runs.push_back({read_run(*rs), SubmitKind::Existing});
      }
      return out;
    }
  }
  const double now = now_seconds();
  const std::string request_text = req.request.dump();
  std::int64_t sweep_seq = 0;
  if (!req.idempotency_key) {
    auto st = db.prepare("SELECT seq FROM sweeps WHERE request_hash = ? AND request = ? ORDER BY seq LIMIT 1");
    st->bind(1, req.request_hash).bind(2, request_text);
    if (st->step()) {
      sweep_seq = sql::Row(*st).integer("seq");
      out.status = SweepStatus::Reused;
    }
  }
  if (sweep_seq == 0) {
    auto st = db.prepare(
        "INSERT INTO sweeps (id, request, created_at, idempotency_key, request_hash) "
        "VALUES ('s' || (SELECT COALESCE(MAX(seq), 0) + 1 FROM sweeps), ?, ?, ?, ?) RETURNING seq");
    st->bind(1, request_text).bind(2, now).bind(3, req.idempotency_key).bind(4, req.request_hash);
    st->step();
    sweep_seq = sql::Row(*st).integer("seq");
  }
  int position = 0;
  for (const auto& spec : req.specs) {
    auto r = runs_.submit_locked(db, spec, req.priority, now);
    auto st = db.prepare("INSERT OR IGNORE INTO sweep_runs (sweep_seq, run_seq, position) VALUES (?, ?, ?)");
    st->bind(1, sweep_seq).bind(2, r.run.seq).bind(3, position++).run();
    out.runs.push_back(std::move(r));
  }
  tx.commit();
  out.sweep = *get_sweep_on(db, std::string(), sweep_seq);
  for (auto& r : out.runs)
    if (std::find(r.run.sweeps.begin(), r.run.sweeps.end(), out.sweep.id) == r.run.sweeps.end())
      r.run.sweeps.push_back(out.sweep.id);
  return out;
}

}  // namespace wetgran::server
