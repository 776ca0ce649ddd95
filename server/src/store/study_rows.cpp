#include "store/study_rows.h"

#include <stdexcept>

#include "daemon/clock.h"
#include "store/run_columns.h"
#include "store/sqlite.h"
#include "store/store_connection.h"
#include "store/stored_enum.h"

namespace wetgran::server {
namespace {

constexpr const char* kStudyColumns =
    "SELECT seq, id, request, state, reason, created_at, updated_at, progress FROM studies ";

StudyRow read_study(const sql::Statement& st) {
  const sql::Row row(st);
  StudyRow s;
  s.seq = row.integer("seq");
  s.id = row.text("id");
  s.request = nlohmann::json::parse(row.text("request"));
  s.state = stored_enum(kStudyStateNames, row, "studies", "state");
  s.reason = row.text("reason");
  s.created_at = row.real("created_at");
  s.updated_at = row.real("updated_at");
  s.progress = nlohmann::json::parse(row.text("progress"));
  return s;
}

std::optional<StudyRow> study_on(sql::Database& db, const std::string& id) {
  auto st = db.prepare(std::string(kStudyColumns) + "WHERE id = ?");
  st->bind(1, id);
  if (!st->step()) return std::nullopt;
  return read_study(*st);
}

}  // namespace

std::pair<StudyRow, std::vector<SubmitOutcome>> StudyRows::create_study(const nlohmann::json& request,
                                                                        const nlohmann::json& progress,
                                                                        const std::vector<RunSpec>& specs,
                                                                        int priority) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    const double now = now_seconds();
    auto st = db.prepare(
        "INSERT INTO studies (id, request, state, created_at, updated_at, progress) "
        "VALUES ('st' || (SELECT COALESCE(MAX(seq), 0) + 1 FROM studies), ?, ?, ?, ?, ?) RETURNING id");
    st->bind(1, request.dump()).bind(2, to_string(StudyState::Running)).bind(3, now).bind(4, now);
    st->bind(5, progress.dump());
    st->step();
    const std::string id = sql::Row(*st).text("id");
    st->reset();
    std::vector<SubmitOutcome> runs;
    int position = 0;
    for (const auto& spec : specs) {
      auto r = runs_.submit_locked(db, spec, priority, now);
      auto link = db.prepare(
          "INSERT OR IGNORE INTO study_runs (study_seq, run_seq, position) "
          "VALUES ((SELECT seq FROM studies WHERE id = ?), ?, ?)");
      link->bind(1, id).bind(2, r.run.seq).bind(3, position++).run();
      runs.push_back(std::move(r));
    }
    tx.commit();
    return std::make_pair(*study_on(db, id), std::move(runs));
  });
}

std::optional<std::vector<SubmitOutcome>> StudyRows::add_study_runs(
    const std::string& id, const std::vector<RunSpec>& specs, int priority, const nlohmann::json& progress,
    const std::vector<std::optional<std::string>>& parents) {
  if (!parents.empty() && parents.size() != specs.size())
    throw std::invalid_argument("add_study_runs: one parent per spec, or none");
  return conn_.with_writer([&](sql::Database& db) -> std::optional<std::vector<SubmitOutcome>> {
    sql::Transaction tx(db);
    auto study = study_on(db, id);
    if (!study || study->state != StudyState::Running) return std::nullopt;
    const double now = now_seconds();
    std::int64_t position = 0;
    {
      auto st = db.prepare("SELECT COALESCE(MAX(position), -1) + 1 AS next FROM study_runs WHERE study_seq = ?");
      st->bind(1, study->seq);
      if (st->step()) position = sql::Row(*st).integer("next");
    }
    std::vector<SubmitOutcome> runs;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const std::string* parent = !parents.empty() && parents[i] ? &*parents[i] : nullptr;
      auto r = runs_.submit_locked(db, specs[i], priority, now, parent);
      auto link = db.prepare("INSERT OR IGNORE INTO study_runs (study_seq, run_seq, position) VALUES (?, ?, ?)");
      link->bind(1, study->seq).bind(2, r.run.seq).bind(3, position++).run();
      runs.push_back(std::move(r));
    }
    auto up = db.prepare("UPDATE studies SET progress = ?, updated_at = ? WHERE seq = ?");
    up->bind(1, progress.dump()).bind(2, now).bind(3, study->seq).run();
    tx.commit();
    return runs;
  });
}

bool StudyRows::update_study(const std::string& id, StudyState state, const std::string& reason,
                             const nlohmann::json& progress) {
  return conn_.with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto st = db.prepare(
        "UPDATE studies SET state = ?, reason = ?, progress = ?, updated_at = ? WHERE id = ? AND state = ?");
    st->bind(1, to_string(state)).bind(2, reason).bind(3, progress.dump()).bind(4, now_seconds()).bind(5, id);
    st->bind(6, to_string(StudyState::Running)).run();
    const bool changed = db.changes() > 0;
    tx.commit();
    return changed;
  });
}

std::optional<StudyRow> StudyRows::get_study(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) { return study_on(db, id); });
}

std::vector<StudyRow> StudyRows::list_studies(std::int64_t after_seq, int limit) {
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(std::string(kStudyColumns) + "WHERE seq > ? ORDER BY seq LIMIT ?");
    st->bind(1, after_seq).bind(2, limit);
    std::vector<StudyRow> out;
    while (st->step()) out.push_back(read_study(*st));
    return out;
  });
}

std::vector<std::string> StudyRows::running_studies() {
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare("SELECT id FROM studies WHERE state = ? ORDER BY seq");
    st->bind(1, to_string(StudyState::Running));
    std::vector<std::string> out;
    while (st->step()) out.push_back(sql::Row(*st).text("id"));
    return out;
  });
}

std::vector<RunRow> StudyRows::study_runs(const std::string& id) {
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(std::string(kRunColumns) +
                         "JOIN study_runs x ON x.run_seq = r.seq JOIN studies t ON t.seq = x.study_seq "
                         "WHERE t.id = ? ORDER BY x.position");
    st->bind(1, id);
    std::vector<RunRow> out;
    while (st->step()) out.push_back(read_run(*st));
    return out;
  });
}

bool StudyRows::run_shared(const std::string& run_id, const std::string& study_id) {
  return conn_.with_reader([&](sql::Database& db) {
    auto st = db.prepare(
        "SELECT EXISTS (SELECT 1 FROM sweep_runs x JOIN runs r ON r.seq = x.run_seq WHERE r.id = ?1) OR "
        "EXISTS (SELECT 1 FROM study_runs x JOIN runs r ON r.seq = x.run_seq JOIN studies t ON t.seq = x.study_seq "
        "WHERE r.id = ?1 AND t.id <> ?2) AS shared");
    st->bind(1, run_id).bind(2, study_id);
    return st->step() && sql::Row(*st).integer("shared") != 0;
  });
}

}  // namespace wetgran::server
