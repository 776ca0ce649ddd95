#include "store/run_rows.h"

#include <algorithm>
#include <limits>

#include "daemon/clock.h"
#include "store/digest_rows.h"
#include "store/result_blobs.h"
#include "store/run_columns.h"
#include "store/sqlite.h"
#include "store/store_connection.h"
#include "store/stored_enum.h"

namespace wetgran::server {
namespace {

// The joins and WHERE clause of the runs `f` selects after seq ?1, from fixed fragments; every value is a bound
// parameter (bind_run_filter). ?8 (the LIMIT), ?12 and ?13 are left to the caller.
std::string run_filter_sql(const RunFilter& f) {
  std::string sqltext;
  if (f.sweep) sqltext += "JOIN sweep_runs x ON x.run_seq = r.seq JOIN sweeps s2 ON s2.seq = x.sweep_seq ";
  if (f.study) sqltext += "JOIN study_runs y ON y.run_seq = r.seq JOIN studies t2 ON t2.seq = y.study_seq ";
  sqltext += "WHERE r.seq > ?1";
  if (f.state) sqltext += " AND r.state = ?2";
  if (f.phi) sqltext += " AND r.phi = ?3";
  if (f.eps) sqltext += " AND r.eps = ?4";
  if (f.L) sqltext += " AND r.L = ?5";
  // shear_rate is a parameter of shear runs only (a cosine run stores 0 in its column).
  if (f.shear_rate) sqltext += " AND r.shear_rate = ?6 AND r.protocol = ?11";
  if (f.sweep) sqltext += " AND s2.id = ?7";
  if (f.protocol) sqltext += " AND r.protocol = ?9";
  if (f.study) sqltext += " AND t2.id = ?10";
  // A run parameter: the path and the value are bound (?14, ?15, ?16, ...); a number compares as a number.
  for (std::size_t i = 0; i < f.params.size(); ++i)
    sqltext += " AND json_extract(r.params, ?" + std::to_string(14 + 2 * i) + ") = ?" + std::to_string(15 + 2 * i);
  return sqltext;
}

void bind_run_filter(sql::Statement& st, const RunFilter& f, std::int64_t after_seq, int limit) {
  st.bind(1, after_seq);
  if (f.state) st.bind(2, to_string(*f.state));
  if (f.phi) st.bind(3, *f.phi);
  if (f.eps) st.bind(4, *f.eps);
  if (f.L) st.bind(5, *f.L);
  if (f.shear_rate) st.bind(6, *f.shear_rate);
  if (f.sweep) st.bind(7, *f.sweep);
  st.bind(8, limit);
  if (f.protocol) st.bind(9, to_string(*f.protocol));
  if (f.study) st.bind(10, *f.study);
  if (f.shear_rate) st.bind(11, to_string(Protocol::Shear));
  for (std::size_t i = 0; i < f.params.size(); ++i) {
    const auto& [name, value] = f.params[i];
    const int at = static_cast<int>(14 + 2 * i);
    st.bind(at, "$." + name);
    if (value.is_string())
      st.bind(at + 1, value.get<std::string>());
    else if (value.is_boolean())
      st.bind(at + 1, static_cast<std::int64_t>(value.get<bool>() ? 1 : 0));
    else
      st.bind(at + 1, value.get<double>());
  }
}

}  // namespace

RunRows::RunRows(StoreConnection& conn, DigestRows& digests, int max_attempts)
    : conn_(conn), digests_(digests), max_attempts_(max_attempts) {
  auto st = conn_.writer().prepare("SELECT COALESCE(MAX(queue_order), 0) + 1 AS next FROM runs");
  if (st->step()) next_queue_order_ = sql::Row(*st).integer("next");
}

std::optional<RunRow> RunRows::get_run_on(sql::Database& db, const std::string& id) {
  auto st = db.prepare(std::string(kRunColumns) + "WHERE r.id = ?");
  st->bind(1, id);
  if (!st->step()) return std::nullopt;
  return read_run(*st);
}

std::optional<RunRow> RunRows::get_run(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) { return get_run_on(db, id); });
}

SubmitOutcome RunRows::submit_locked(sql::Database& db, const RunSpec& spec, int priority, double now,
                                     const std::string* parent) {
  const std::string id = spec_hash(spec);
  if (auto existing = get_run_on(db, id)) {
    if (existing->state != RunState::Cancelled) return {*existing, SubmitKind::Existing};
    auto st = db.prepare(
        "UPDATE runs SET state = ?, priority = ?, queue_order = ?, started_at = NULL, finished_at = NULL, "
        "cpu_seconds = NULL, wall_seconds = NULL, error = NULL, attempts = 0 WHERE id = ?");
    st->bind(1, to_string(RunState::Queued)).bind(2, priority).bind(3, next_queue_order_++).bind(4, id).run();
    return {*get_run_on(db, id), SubmitKind::Requeued};
  }
  auto st = db.prepare(
      "INSERT INTO runs (id, state, priority, queue_order, phi, eps, shear_rate, L, seed, params, created_at, "
      "protocol, parent) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st->bind(1, id)
      .bind(2, to_string(RunState::Queued))
      .bind(3, priority)
      .bind(4, next_queue_order_++)
      .bind(5, spec.phi)
      .bind(6, spec.eps)
      .bind(7, spec.shear_rate)
      .bind(8, spec.L)
      .bind(9, static_cast<std::int64_t>(spec.seed))
      .bind(10, to_json(spec).dump())
      .bind(11, now)
      .bind(12, to_string(spec.protocol))
      .bind(13, parent ? std::optional<std::string>(*parent) : std::nullopt)
      .run();
  return {*get_run_on(db, id), SubmitKind::Created};
}

SubmitOutcome RunRows::submit(const RunSpec& spec, int priority) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(db, spec, priority, now_seconds());
    tx.commit();
    return out;
  });
}

SubmitOutcome RunRows::extend(const std::string& parent, const RunSpec& spec, int priority) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(db, spec, priority, now_seconds(), &parent);
    tx.commit();
    return out;
  });
}

bool RunRows::import_done(const RunSpec& spec, int priority, const Completion& c, double created_at) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(db, spec, priority, created_at);
    if (out.kind != SubmitKind::Created) return false;
    {
      auto st = db.prepare("UPDATE runs SET state = ?, started_at = ?, attempts = 1 WHERE seq = ?");
      st->bind(1, to_string(RunState::Running)).bind(2, created_at).bind(3, out.run.seq).run();
    }
    auto slice = complete_locked(db, out.run.id, c);
    if (!slice) return false;
    tx.commit();
    digests_.bump_slice(slice->first, slice->second);
    return true;
  });
}

std::vector<RunRow> RunRows::list_runs(const RunFilter& f, std::int64_t after_seq, int limit) {
  const std::string sqltext = kRunColumns + run_filter_sql(f) + " ORDER BY r.seq LIMIT ?8";
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    bind_run_filter(*st, f, after_seq, limit);
    std::vector<RunRow> out;
    while (st->step()) out.push_back(read_run(*st));
    return out;
  });
}

std::map<std::string, int> RunRows::state_counts() {
  return conn_.with_reader([&](sql::Database& db) {
    std::map<std::string, int> out;
    for (const auto& name : kRunStateNames.names()) out[name] = 0;
    auto st = db.prepare("SELECT state, count(*) AS n FROM runs GROUP BY state");
    while (st->step()) {
      const sql::Row row(*st);
      out[counted_state(row, "runs")] = static_cast<int>(row.integer("n"));
    }
    return out;
  });
}

std::vector<PendingCount> RunRows::pending(RunFilter f) {
  f.state.reset();
  f.protocol = Protocol::Shear;
  const std::string sqltext =
      "SELECT r.phi AS phi, r.shear_rate AS shear_rate, sum(r.state = ?12) AS queued, sum(r.state = ?13) AS running "
      "FROM runs r " +
      run_filter_sql(f) + " AND r.state IN (?12, ?13) GROUP BY r.phi, r.shear_rate " +
      "ORDER BY r.phi, r.shear_rate LIMIT ?8";
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    bind_run_filter(*st, f, 0, std::numeric_limits<int>::max());
    st->bind(12, to_string(RunState::Queued)).bind(13, to_string(RunState::Running));
    std::vector<PendingCount> out;
    while (st->step()) {
      const sql::Row row(*st);
      out.push_back({row.real("phi"), row.real("shear_rate"), static_cast<int>(row.integer("queued")),
                     static_cast<int>(row.integer("running"))});
    }
    return out;
  });
}

std::optional<RunRow> RunRows::claim_next() {
  return claim_next_if([](const RunRow&) { return ClaimDecision::Claim; });
}

std::optional<RunRow> RunRows::claim_next_if(const std::function<ClaimDecision(const RunRow&)>& decide) {
  return conn_.with_writer([&](sql::Database& db) -> std::optional<RunRow> {
    sql::Transaction tx(db);
    std::optional<std::string> id;
    {
      auto st = db.prepare(std::string(kRunColumns) + "WHERE r.state = ? ORDER BY r.priority DESC, r.queue_order");
      st->bind(1, to_string(RunState::Queued));
      while (st->step()) {
        const RunRow row = read_run(*st);
        const ClaimDecision d = decide(row);
        if (d == ClaimDecision::Skip) continue;
        if (d == ClaimDecision::Claim) id = row.id;
        break;
      }
    }
    if (!id) return std::nullopt;
    {
      auto st = db.prepare(
          "UPDATE runs SET state = ?1, started_at = ?2, attempts = attempts + 1, finished_at = NULL "
          "WHERE id = ?3 AND state = ?4");
      st->bind(1, to_string(RunState::Running)).bind(2, now_seconds()).bind(3, *id).bind(4, to_string(RunState::Queued));
      st->run();
    }
    auto row = get_run_on(db, *id);
    tx.commit();
    return row;
  });
}

bool RunRows::complete(const std::string& id, const Completion& c) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto slice = complete_locked(db, id, c);
    if (!slice) return false;
    tx.commit();
    digests_.bump_slice(slice->first, slice->second);
    return true;
  });
}

std::optional<std::pair<double, double>> RunRows::complete_locked(sql::Database& db, const std::string& id,
                                                                  const Completion& c) {
  std::int64_t seq = 0;
  DigestPoint point;
  {
    auto st = db.prepare(
        "UPDATE runs SET state = ?1, finished_at = ?2, cpu_seconds = ?3, wall_seconds = ?4, error = NULL, note = ?5 "
        "WHERE id = ?6 AND state = ?7 RETURNING seq, phi, eps, L, shear_rate");
    st->bind(1, to_string(RunState::Done)).bind(2, now_seconds()).bind(3, c.cpu_seconds).bind(4, c.wall_seconds);
    st->bind(5, c.note).bind(6, id).bind(7, to_string(RunState::Running));
    if (!st->step()) return std::nullopt;
    const sql::Row row(*st);
    seq = row.integer("seq");
    point = {row.real("phi"), row.real("eps"), row.real("L"), row.real("shear_rate")};
    st->run();
  }
  ResultBlobs::write_locked(db, seq, c);
  DigestRows::write_locked(db, seq, point, c.digests);
  return std::make_pair(point.eps, point.L);
}

bool RunRows::fail(const std::string& id, const std::string& error, double cpu_seconds, double wall_seconds,
                   const std::optional<std::string>& note) {
  return conn_.with_writer([&](sql::Database& db) {
    auto st = db.prepare(
        "UPDATE runs SET state = ?1, error = ?2, finished_at = ?3, cpu_seconds = ?4, wall_seconds = ?5, note = ?6 "
        "WHERE id = ?7 AND state = ?8");
    st->bind(1, to_string(RunState::Failed)).bind(2, error).bind(3, now_seconds()).bind(4, cpu_seconds);
    st->bind(5, wall_seconds).bind(6, note).bind(7, id).bind(8, to_string(RunState::Running));
    st->run();
    return db.changes() > 0;
  });
}

bool RunRows::requeue(const std::string& id) {
  return conn_.with_writer([&](sql::Database& db) {
    auto st = db.prepare("UPDATE runs SET state = ?1, started_at = NULL WHERE id = ?2 AND state = ?3");
    st->bind(1, to_string(RunState::Queued)).bind(2, id).bind(3, to_string(RunState::Running)).run();
    return db.changes() > 0;
  });
}

bool RunRows::unclaim(const std::string& id) {
  return conn_.with_writer([&](sql::Database& db) {
    auto st = db.prepare(
        "UPDATE runs SET state = ?1, started_at = NULL, attempts = max(attempts - 1, 0) WHERE id = ?2 AND state = ?3");
    st->bind(1, to_string(RunState::Queued)).bind(2, id).bind(3, to_string(RunState::Running)).run();
    return db.changes() > 0;
  });
}

TransitionOutcome RunRows::transition(const std::string& id, std::initializer_list<RunState> from,
                                      const std::function<void(sql::Database&, const RunRow&)>& update) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    TransitionOutcome out;
    auto row = get_run_on(db, id);
    if (!row) return out;
    out.previous = row->state;
    if (std::find(from.begin(), from.end(), row->state) == from.end()) {
      out.status = Transition::WrongState;
      out.run = row;
      return out;
    }
    update(db, *row);
    out.run = get_run_on(db, id);
    out.status = Transition::Ok;
    tx.commit();
    return out;
  });
}

TransitionOutcome RunRows::cancel(const std::string& id) {
  return transition(id, {RunState::Queued, RunState::Running}, [&](sql::Database& db, const RunRow& row) {
    auto st = db.prepare("UPDATE runs SET state = ?, finished_at = ? WHERE seq = ?");
    st->bind(1, to_string(RunState::Cancelled)).bind(2, now_seconds()).bind(3, row.seq).run();
  });
}

TransitionOutcome RunRows::retry(const std::string& id) {
  return transition(id, {RunState::Failed, RunState::Cancelled}, [&](sql::Database& db, const RunRow& row) {
    auto st = db.prepare(
        "UPDATE runs SET state = ?, queue_order = ?, started_at = NULL, finished_at = NULL, cpu_seconds = NULL, "
        "wall_seconds = NULL, error = NULL, attempts = 0 WHERE seq = ?");
    st->bind(1, to_string(RunState::Queued)).bind(2, next_queue_order_++).bind(3, row.seq).run();
  });
}

std::pair<int, int> RunRows::recover_interrupted() {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    int failed = 0, requeued = 0;
    {
      auto st = db.prepare(
          "UPDATE runs SET state = ?1, finished_at = ?2, error = 'interrupted ' || attempts || "
          "' times (the daemon stopped while it ran); retry with POST /v1/runs/{id}/retry' "
          "WHERE state = ?3 AND attempts >= ?4");
      st->bind(1, to_string(RunState::Failed)).bind(2, now_seconds()).bind(3, to_string(RunState::Running));
      st->bind(4, max_attempts_).run();
      failed = db.changes();
    }
    {
      auto st = db.prepare("UPDATE runs SET state = ?, started_at = NULL WHERE state = ?");
      st->bind(1, to_string(RunState::Queued)).bind(2, to_string(RunState::Running)).run();
      requeued = db.changes();
    }
    tx.commit();
    return std::make_pair(requeued, failed);
  });
}

}  // namespace wetgran::server
