#include "store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <limits>
#include <sstream>

#include "clock.h"
#include "sqlite.h"

namespace wetgran::server {

struct Store::Reader {
  std::mutex mu;
  std::unique_ptr<sql::Database> db;
};

namespace {

constexpr const char* kRunColumns =
    "SELECT r.seq, r.id, r.state, r.priority, r.params, r.created_at, r.started_at, r.finished_at, "
    "r.cpu_seconds, r.wall_seconds, r.error, r.attempts, "
    "(SELECT group_concat(s.id, ',') FROM sweep_runs sr JOIN sweeps s ON s.seq = sr.sweep_seq "
    "WHERE sr.run_seq = r.seq), r.protocol, r.parent, r.note FROM runs r ";

RunRow read_run(const sql::Statement& st) {
  RunRow r;
  r.seq = st.get_int(0);
  r.id = st.get_text(1);
  r.state = run_state_from_string(st.get_text(2)).value_or(RunState::Failed);
  r.priority = static_cast<int>(st.get_int(3));
  r.params = nlohmann::json::parse(st.get_text(4));
  r.created_at = st.get_double(5);
  r.started_at = st.get_opt_double(6);
  r.finished_at = st.get_opt_double(7);
  r.cpu_seconds = st.get_opt_double(8);
  r.wall_seconds = st.get_opt_double(9);
  r.error = st.get_text(10);
  r.attempts = static_cast<int>(st.get_int(11));
  if (!st.is_null(12)) {
    std::stringstream ss(st.get_text(12));
    for (std::string s; std::getline(ss, s, ',');) r.sweeps.push_back(s);
  }
  r.protocol = protocol_from_string(st.get_text(13));
  if (!st.is_null(14)) r.parent = st.get_text(14);
  if (!st.is_null(15)) r.note = st.get_text(15);
  return r;
}

// Schema version 1. Each later version appends one migration step to kMigrations.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) STRICT;
CREATE TABLE runs (
  seq          INTEGER PRIMARY KEY,
  id           TEXT NOT NULL UNIQUE,
  state        TEXT NOT NULL CHECK (state IN ('queued','running','done','failed','cancelled')),
  priority     INTEGER NOT NULL DEFAULT 0,
  queue_order  INTEGER NOT NULL,
  phi          REAL NOT NULL,
  eps          REAL NOT NULL,
  shear_rate   REAL NOT NULL,
  L            REAL NOT NULL,
  seed         INTEGER NOT NULL,
  params       TEXT NOT NULL,
  created_at   REAL NOT NULL,
  started_at   REAL,
  finished_at  REAL,
  cpu_seconds  REAL,
  wall_seconds REAL,
  error        TEXT,
  attempts     INTEGER NOT NULL DEFAULT 0
) STRICT;
CREATE INDEX runs_state_seq ON runs (state, seq);
CREATE INDEX runs_point ON runs (eps, L, phi, shear_rate, state);
CREATE INDEX runs_queue ON runs (priority DESC, queue_order) WHERE state = 'queued';
CREATE TABLE results (
  run_seq        INTEGER PRIMARY KEY REFERENCES runs (seq) ON DELETE CASCADE,
  encoding       TEXT NOT NULL,
  body           BLOB NOT NULL,
  frame_encoding TEXT,
  frame          BLOB
) STRICT;
CREATE TABLE digests (
  variant    INTEGER NOT NULL,
  eps        REAL NOT NULL,
  L          REAL NOT NULL,
  phi        REAL NOT NULL,
  shear_rate REAL NOT NULL,
  run_seq    INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  body       TEXT NOT NULL,
  PRIMARY KEY (variant, eps, L, phi, shear_rate, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX digests_run ON digests (run_seq);
CREATE TABLE sweeps (
  seq             INTEGER PRIMARY KEY,
  id              TEXT NOT NULL UNIQUE,
  request         TEXT NOT NULL,
  created_at      REAL NOT NULL,
  idempotency_key TEXT UNIQUE,
  request_hash    TEXT NOT NULL
) STRICT;
CREATE TABLE sweep_runs (
  sweep_seq INTEGER NOT NULL REFERENCES sweeps (seq) ON DELETE CASCADE,
  run_seq   INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  position  INTEGER NOT NULL,
  PRIMARY KEY (sweep_seq, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX sweep_runs_run ON sweep_runs (run_seq);
)sql";

// Schema version 2: the protocol of every run (the runs of a version 1 store are all shear runs), and the
// column of a cosine run's digest (the critical-force analysis reads it; shear runs keep theirs in digests).
constexpr const char* kSchemaV2 = R"sql(
ALTER TABLE runs ADD COLUMN protocol TEXT NOT NULL DEFAULT 'shear';
ALTER TABLE results ADD COLUMN cosine_digest TEXT;
CREATE INDEX runs_protocol_point ON runs (protocol, eps, L, phi, state);
)sql";

// Schema version 3, studies (docs/api.md, Studies): a study's request, its state and what its planner last wrote (estimate,
// decisions, history), and the runs it submitted (shared with sweeps and other studies by run identity).
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE studies (
  seq        INTEGER PRIMARY KEY,
  id         TEXT NOT NULL UNIQUE,
  request    TEXT NOT NULL,
  state      TEXT NOT NULL CHECK (state IN ('running','met','budget_spent','out_of_reach','model_rejected','cancelled')),
  reason     TEXT NOT NULL DEFAULT '',
  created_at REAL NOT NULL,
  updated_at REAL NOT NULL,
  progress   TEXT NOT NULL DEFAULT '{}'
) STRICT;
CREATE INDEX studies_state ON studies (state);
CREATE TABLE study_runs (
  study_seq INTEGER NOT NULL REFERENCES studies (seq) ON DELETE CASCADE,
  run_seq   INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  position  INTEGER NOT NULL,
  PRIMARY KEY (study_seq, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX study_runs_run ON study_runs (run_seq);
)sql";

// Schema version 4: the run a run extends (POST /v1/runs/{id}/extend), NULL for every other run.
constexpr const char* kSchemaV4 = R"sql(
ALTER TABLE runs ADD COLUMN parent TEXT;
)sql";

// Schema version 5: a note on the run's last computation (a checkpoint it could not use), NULL when none.
constexpr const char* kSchemaV5 = R"sql(
ALTER TABLE runs ADD COLUMN note TEXT;
)sql";

// kMigrations[v] migrates a store at schema version v to v + 1 (v = 0: an empty file).
const std::vector<const char*> kMigrations = {kSchemaV1, kSchemaV2, kSchemaV3, kSchemaV4, kSchemaV5};

std::string state_str(RunState s) { return std::string(to_string(s)); }

}  // namespace

template <class F>
auto Store::with_reader(F&& f) {
  static std::atomic<unsigned> next{0};
  for (auto& r : readers_) {
    if (r->mu.try_lock()) {
      std::lock_guard<std::mutex> g(r->mu, std::adopt_lock);
      return f(*r->db);
    }
  }
  auto& r = *readers_[next++ % readers_.size()];
  std::lock_guard<std::mutex> g(r.mu);
  return f(*r.db);
}

template <class F>
auto Store::with_writer(F&& f) {
  std::lock_guard<std::mutex> g(write_mu_);
  const std::int64_t before = writer_->total_changes();
  try {
    auto out = f(*writer_);
    if (writer_->total_changes() != before) health_.succeeded();
    return out;
  } catch (const StoreError& e) {
    if (e.storage_fault()) health_.failed(e);
    throw;
  }
}

Store::Store(const std::string& path, StoreOptions options) : path_(path), options_(options) {
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
  if (options_.create) flags |= SQLITE_OPEN_CREATE;
  try {
    writer_ = std::make_unique<sql::Database>(path, flags);
  } catch (const sql::Error& e) {
    throw StoreError(StoreError::Kind::CannotOpen, std::string("cannot open store: ") + e.what());
  }
  lock_file();
  open_schema();
  if (options_.max_pages > 0) {
    const std::string pragma = "PRAGMA max_page_count = " + std::to_string(options_.max_pages);
    writer_->exec(pragma.c_str());  // an integer formatted by us: PRAGMA takes no bound parameters
  }
  for (int i = 0; i < std::max(1, options_.readers); ++i) {
    auto r = std::make_unique<Reader>();
    r->db = std::make_unique<sql::Database>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
    r->db->exec("PRAGMA foreign_keys = ON");
    readers_.push_back(std::move(r));
  }
}

Store::~Store() {
  readers_.clear();
  if (writer_) {
    try {
      writer_->exec("PRAGMA optimize");
    } catch (...) {
    }
  }
  writer_.reset();
  if (lock_fd_ >= 0) ::close(lock_fd_);  // after SQLite closed its descriptors (POSIX lock semantics)
}

void Store::lock_file() {
  lock_fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (lock_fd_ < 0)
    throw StoreError(StoreError::Kind::CannotOpen, "cannot open store " + path_ + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    throw StoreError(StoreError::Kind::Locked,
                     "store " + path_ + " is in use by another wgserverd (" + std::strerror(err) + ")");
  }
}

void Store::open_schema() {
  auto& db = *writer_;
  std::int64_t app_id = 0, version = 0, tables = 0;
  try {
    {
      auto st = db.prepare("PRAGMA application_id");
      if (st->step()) app_id = st->get_int(0);
    }
    {
      auto st = db.prepare("PRAGMA user_version");
      if (st->step()) version = st->get_int(0);
    }
    {
      auto st = db.prepare("SELECT count(*) FROM sqlite_schema");
      if (st->step()) tables = st->get_int(0);
    }
  } catch (const sql::Error& e) {
    if (e.code() == SQLITE_NOTADB)
      throw StoreError(StoreError::Kind::NotADatabase, "store " + path_ + " is not an SQLite database: " + e.what());
    throw StoreError(StoreError::Kind::CannotOpen, "cannot read store " + path_ + ": " + e.what());
  }
  if (app_id != kApplicationId) {
    if (app_id != 0 || tables != 0)
      throw StoreError(StoreError::Kind::NotOurs,
                       "store " + path_ + " is an SQLite database but not a wetgran store (application_id " +
                           std::to_string(app_id) + ", " + std::to_string(tables) + " schema objects)");
    version = 0;
  }
  if (version > kSchemaVersion)
    throw StoreError(StoreError::Kind::TooNew, "store " + path_ + " has schema version " + std::to_string(version) +
                                                   ", newer than this wgserverd (" + std::to_string(kSchemaVersion) +
                                                   "): upgrade wgserverd");
  try {
    db.exec("PRAGMA journal_mode = WAL");
    db.exec("PRAGMA synchronous = NORMAL");
    db.exec("PRAGMA foreign_keys = ON");
    if (version < kSchemaVersion) migrate(static_cast<int>(version));
    db.exec("PRAGMA quick_check");
    auto st = db.prepare("SELECT COALESCE(MAX(queue_order), 0) + 1 FROM runs");
    if (st->step()) next_queue_order_ = st->get_int(0);
  } catch (const sql::Error& e) {
    throw StoreError(e.storage_fault() ? e.kind() : StoreError::Kind::Corrupt,
                     "cannot prepare store " + path_ + ": " + e.what());
  }
}

void Store::migrate(int from) {
  auto& db = *writer_;
  for (int v = from; v < kSchemaVersion; ++v) {
    sql::Transaction tx(db);
    db.exec(kMigrations.at(static_cast<std::size_t>(v)));
    const std::string pragmas = "PRAGMA application_id = " + std::to_string(kApplicationId) +
                                "; PRAGMA user_version = " + std::to_string(v + 1);
    db.exec(pragmas.c_str());  // integers formatted by us: PRAGMA takes no bound parameters
    auto st = db.prepare("INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', ?), ('engine_version', ?)");
    st->bind(1, std::to_string(v + 1)).bind(2, kEngineVersion).run();
    tx.commit();
  }
}

int Store::schema_version() const {
  auto st = writer_->prepare("PRAGMA user_version");
  return st->step() ? static_cast<int>(st->get_int(0)) : 0;
}

std::optional<RunRow> Store::get_run_on(sql::Database& db, const std::string& id) {
  auto st = db.prepare(std::string(kRunColumns) + "WHERE r.id = ?");
  st->bind(1, id);
  if (!st->step()) return std::nullopt;
  return read_run(*st);
}

std::optional<RunRow> Store::get_run(const std::string& id) {
  return with_reader([&](sql::Database& db) { return get_run_on(db, id); });
}

SubmitOutcome Store::submit_locked(const RunSpec& spec, int priority, double now, const std::string* parent) {
  auto& db = *writer_;
  const std::string id = spec_hash(spec);
  if (auto existing = get_run_on(db, id)) {
    if (existing->state != RunState::Cancelled) return {*existing, SubmitKind::Existing};
    auto st = db.prepare(
        "UPDATE runs SET state = 'queued', priority = ?, queue_order = ?, started_at = NULL, finished_at = NULL, "
        "cpu_seconds = NULL, wall_seconds = NULL, error = NULL, attempts = 0 WHERE id = ?");
    st->bind(1, priority).bind(2, next_queue_order_++).bind(3, id).run();
    return {*get_run_on(db, id), SubmitKind::Requeued};
  }
  auto st = db.prepare(
      "INSERT INTO runs (id, state, priority, queue_order, phi, eps, shear_rate, L, seed, params, created_at, "
      "protocol, parent) VALUES (?, 'queued', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st->bind(1, id)
      .bind(2, priority)
      .bind(3, next_queue_order_++)
      .bind(4, spec.phi)
      .bind(5, spec.eps)
      .bind(6, spec.shear_rate)
      .bind(7, spec.L)
      .bind(8, static_cast<std::int64_t>(spec.seed))
      .bind(9, to_json(spec).dump())
      .bind(10, now)
      .bind(11, std::string(to_string(spec.protocol)))
      .bind(12, parent ? std::optional<std::string>(*parent) : std::nullopt)
      .run();
  return {*get_run_on(db, id), SubmitKind::Created};
}

SubmitOutcome Store::submit(const RunSpec& spec, int priority) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(spec, priority, now_seconds());
    tx.commit();
    return out;
  });
}

SubmitOutcome Store::extend(const std::string& parent, const RunSpec& spec, int priority) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(spec, priority, now_seconds(), &parent);
    tx.commit();
    return out;
  });
}

bool Store::import_done(const RunSpec& spec, int priority, const Completion& c, double created_at) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto out = submit_locked(spec, priority, created_at);
    if (out.kind != SubmitKind::Created) return false;
    {
      auto st = db.prepare("UPDATE runs SET state = 'running', started_at = ?, attempts = 1 WHERE seq = ?");
      st->bind(1, created_at).bind(2, out.run.seq).run();
    }
    auto slice = complete_locked(out.run.id, c);
    if (!slice) return false;
    tx.commit();
    bump_slice(*slice);
    return true;
  });
}

std::optional<SweepRow> Store::get_sweep_on(sql::Database& db, const std::string& where_id, std::int64_t where_seq) {
  auto st = db.prepare(
      "SELECT seq, id, request, created_at, idempotency_key FROM sweeps WHERE id = ? OR seq = ?");
  st->bind(1, where_id).bind(2, where_seq);
  if (!st->step()) return std::nullopt;
  SweepRow s;
  s.seq = st->get_int(0);
  s.id = st->get_text(1);
  s.request = nlohmann::json::parse(st->get_text(2));
  s.created_at = st->get_double(3);
  if (!st->is_null(4)) s.idempotency_key = st->get_text(4);
  auto c = db.prepare(
      "SELECT r.state, count(*) FROM sweep_runs sr JOIN runs r ON r.seq = sr.run_seq WHERE sr.sweep_seq = ? "
      "GROUP BY r.state");
  c->bind(1, s.seq);
  for (RunState state : kRunStates) s.counts[std::string(to_string(state))] = 0;
  while (c->step()) {
    const int n = static_cast<int>(c->get_int(1));
    s.counts[c->get_text(0)] = n;
    s.total += n;
  }
  return s;
}

std::optional<SweepRow> Store::get_sweep(const std::string& id) {
  return with_reader([&](sql::Database& db) { return get_sweep_on(db, id, -1); });
}

std::vector<SweepRow> Store::list_sweeps(std::int64_t after_seq, int limit) {
  return with_reader([&](sql::Database& db) {
    std::vector<std::int64_t> seqs;
    {
      auto st = db.prepare("SELECT seq FROM sweeps WHERE seq > ? ORDER BY seq LIMIT ?");
      st->bind(1, after_seq).bind(2, limit);
      while (st->step()) seqs.push_back(st->get_int(0));
    }
    std::vector<SweepRow> out;
    for (auto seq : seqs)
      if (auto s = get_sweep_on(db, std::string(), seq)) out.push_back(std::move(*s));
    return out;
  });
}

SweepOutcome Store::create_sweep(const SweepRequest& req) {
  return with_writer([&](sql::Database& db) { return create_sweep_locked(db, req); });
}

SweepOutcome Store::create_sweep_locked(sql::Database& db, const SweepRequest& req) {
  sql::Transaction tx(db);
  SweepOutcome out;
  if (req.idempotency_key) {
    auto st = db.prepare("SELECT seq, request_hash FROM sweeps WHERE idempotency_key = ?");
    st->bind(1, *req.idempotency_key);
    if (st->step()) {
      const auto seq = st->get_int(0);
      const bool same = st->get_text(1) == req.request_hash;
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
      sweep_seq = st->get_int(0);
      out.status = SweepStatus::Reused;
    }
  }
  if (sweep_seq == 0) {
    auto st = db.prepare(
        "INSERT INTO sweeps (id, request, created_at, idempotency_key, request_hash) "
        "VALUES ('s' || (SELECT COALESCE(MAX(seq), 0) + 1 FROM sweeps), ?, ?, ?, ?) RETURNING seq");
    st->bind(1, request_text).bind(2, now).bind(3, req.idempotency_key).bind(4, req.request_hash);
    st->step();
    sweep_seq = st->get_int(0);
  }
  int position = 0;
  for (const auto& spec : req.specs) {
    auto r = submit_locked(spec, req.priority, now);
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

namespace {

// The joins and WHERE clause of the runs `f` selects after seq ?1, from fixed fragments; every value is a bound
// parameter (bind_run_filter). ?8 is left to the caller (the LIMIT).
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
  if (f.shear_rate) sqltext += " AND r.shear_rate = ?6 AND r.protocol = 'shear'";
  if (f.sweep) sqltext += " AND s2.id = ?7";
  if (f.protocol) sqltext += " AND r.protocol = ?9";
  if (f.study) sqltext += " AND t2.id = ?10";
  // A run parameter: the path and the value are bound (?11, ?12, ?13, ...); a number compares as a number.
  for (std::size_t i = 0; i < f.params.size(); ++i)
    sqltext += " AND json_extract(r.params, ?" + std::to_string(11 + 2 * i) + ") = ?" + std::to_string(12 + 2 * i);
  return sqltext;
}

void bind_run_filter(sql::Statement& st, const RunFilter& f, std::int64_t after_seq, int limit) {
  st.bind(1, after_seq);
  if (f.state) st.bind(2, state_str(*f.state));
  if (f.phi) st.bind(3, *f.phi);
  if (f.eps) st.bind(4, *f.eps);
  if (f.L) st.bind(5, *f.L);
  if (f.shear_rate) st.bind(6, *f.shear_rate);
  if (f.sweep) st.bind(7, *f.sweep);
  st.bind(8, limit);
  if (f.protocol) st.bind(9, std::string(to_string(*f.protocol)));
  if (f.study) st.bind(10, *f.study);
  for (std::size_t i = 0; i < f.params.size(); ++i) {
    const auto& [name, value] = f.params[i];
    const int at = static_cast<int>(11 + 2 * i);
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

std::vector<RunRow> Store::list_runs(const RunFilter& f, std::int64_t after_seq, int limit) {
  const std::string sqltext = kRunColumns + run_filter_sql(f) + " ORDER BY r.seq LIMIT ?8";
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    bind_run_filter(*st, f, after_seq, limit);
    std::vector<RunRow> out;
    while (st->step()) out.push_back(read_run(*st));
    return out;
  });
}

namespace {
std::optional<Blob> read_blob(sql::Database& db, const std::string& id, bool frame) {
  auto st = db.prepare(frame ? "SELECT x.frame_encoding, x.frame FROM results x JOIN runs r ON r.seq = x.run_seq "
                               "WHERE r.id = ? AND r.state = 'done'"
                             : "SELECT x.encoding, x.body FROM results x JOIN runs r ON r.seq = x.run_seq "
                               "WHERE r.id = ? AND r.state = 'done'");
  st->bind(1, id);
  if (!st->step() || st->is_null(1)) return std::nullopt;
  Blob b;
  b.encoding = st->get_text(0);
  auto bytes = st->get_blob(1);
  b.data.assign(bytes.begin(), bytes.end());
  return b;
}
}  // namespace

std::optional<Blob> Store::result(const std::string& id) {
  return with_reader([&](sql::Database& db) { return read_blob(db, id, false); });
}
std::optional<Blob> Store::frame(const std::string& id) {
  return with_reader([&](sql::Database& db) { return read_blob(db, id, true); });
}

std::optional<BlobRef> Store::blob_ref(const std::string& id, bool frame) {
  return with_reader([&](sql::Database& db) -> std::optional<BlobRef> {
    auto st = db.prepare(frame ? "SELECT r.seq, x.frame_encoding, length(x.frame) FROM results x "
                                 "JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = 'done'"
                               : "SELECT r.seq, x.encoding, length(x.body) FROM results x "
                                 "JOIN runs r ON r.seq = x.run_seq WHERE r.id = ? AND r.state = 'done'");
    st->bind(1, id);
    if (!st->step() || st->is_null(2)) return std::nullopt;
    return BlobRef{id, st->get_int(0), frame, st->get_text(1), st->get_int(2)};
  });
}

std::string Store::read_piece(const BlobRef& ref, std::int64_t offset, std::size_t n) {
  return with_reader([&](sql::Database& db) {
    sql::Transaction tx(db, false);  // the state check and the read see one snapshot
    {
      auto st = db.prepare("SELECT state = 'done' FROM runs WHERE seq = ? AND id = ?");
      st->bind(1, ref.run_seq).bind(2, ref.run_id);
      if (!st->step() || st->get_int(0) == 0)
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

std::map<std::string, int> Store::state_counts() {
  return with_reader([&](sql::Database& db) {
    std::map<std::string, int> out;
    for (RunState state : kRunStates) out[std::string(to_string(state))] = 0;
    auto st = db.prepare("SELECT state, count(*) FROM runs GROUP BY state");
    while (st->step()) out[st->get_text(0)] = static_cast<int>(st->get_int(1));
    return out;
  });
}

std::vector<DigestRow> Store::digests(int variant, double eps, double L, std::optional<double> phi) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(phi ? "SELECT d.phi, d.body, r.id FROM digests d JOIN runs r ON r.seq = d.run_seq "
                               "WHERE d.variant = ? AND d.eps = ? AND d.L = ? AND d.phi = ? "
                               "ORDER BY d.phi, d.shear_rate, d.run_seq"
                             : "SELECT d.phi, d.body, r.id FROM digests d JOIN runs r ON r.seq = d.run_seq "
                               "WHERE d.variant = ? AND d.eps = ? AND d.L = ? "
                               "ORDER BY d.phi, d.shear_rate, d.run_seq");
    st->bind(1, variant).bind(2, eps).bind(3, L);
    if (phi) st->bind(4, *phi);
    std::vector<DigestRow> out;
    while (st->step()) out.push_back({st->get_double(0), st->get_text(1), st->get_text(2)});
    return out;
  });
}

std::vector<std::pair<std::string, double>> Store::done_runs(double eps, double L, std::optional<double> phi) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(phi ? "SELECT id, phi FROM runs WHERE eps = ? AND L = ? AND phi = ? AND state = 'done' "
                               "AND protocol = 'shear' ORDER BY phi, shear_rate, seq"
                             : "SELECT id, phi FROM runs WHERE eps = ? AND L = ? AND state = 'done' "
                               "AND protocol = 'shear' ORDER BY phi, shear_rate, seq");
    st->bind(1, eps).bind(2, L);
    if (phi) st->bind(3, *phi);
    std::vector<std::pair<std::string, double>> out;
    while (st->step()) out.emplace_back(st->get_text(0), st->get_double(1));
    return out;
  });
}

std::vector<CosineDigestRow> Store::cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                                   std::optional<double> L) {
  // The WHERE clause is chosen from fixed fragments; every value is a bound parameter.
  std::string sqltext =
      "SELECT r.id, r.phi, r.eps, r.L, x.cosine_digest FROM runs r JOIN results x ON x.run_seq = r.seq "
      "WHERE r.protocol = 'cosine' AND r.state = 'done' AND x.cosine_digest IS NOT NULL";
  if (phi) sqltext += " AND r.phi = ?1";
  if (eps) sqltext += " AND r.eps = ?2";
  if (L) sqltext += " AND r.L = ?3";
  sqltext += " ORDER BY r.eps, r.L, r.phi, r.seq";
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    if (phi) st->bind(1, *phi);
    if (eps) st->bind(2, *eps);
    if (L) st->bind(3, *L);
    std::vector<CosineDigestRow> out;
    while (st->step())
      out.push_back({st->get_text(0), st->get_double(1), st->get_double(2), st->get_double(3), st->get_text(4)});
    return out;
  });
}

std::vector<PendingCount> Store::pending(RunFilter f) {
  f.state.reset();
  f.protocol = Protocol::Shear;
  const std::string sqltext =
      "SELECT r.phi, r.shear_rate, sum(r.state = 'queued'), sum(r.state = 'running') FROM runs r " +
      run_filter_sql(f) + " AND r.state IN ('queued', 'running') GROUP BY r.phi, r.shear_rate " +
      "ORDER BY r.phi, r.shear_rate LIMIT ?8";
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(sqltext);
    bind_run_filter(*st, f, 0, std::numeric_limits<int>::max());
    std::vector<PendingCount> out;
    while (st->step())
      out.push_back({st->get_double(0), st->get_double(1), static_cast<int>(st->get_int(2)),
                     static_cast<int>(st->get_int(3))});
    return out;
  });
}

std::optional<RunRow> Store::claim_next() {
  return claim_next_if([](const RunRow&) { return ClaimDecision::Claim; });
}

std::optional<RunRow> Store::claim_next_if(const std::function<ClaimDecision(const RunRow&)>& decide) {
  return with_writer([&](sql::Database& db) -> std::optional<RunRow> {
    sql::Transaction tx(db);
    std::optional<std::string> id;
    {
      auto st = db.prepare(std::string(kRunColumns) +
                           "WHERE r.state = 'queued' ORDER BY r.priority DESC, r.queue_order");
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
          "UPDATE runs SET state = 'running', started_at = ?, attempts = attempts + 1, finished_at = NULL "
          "WHERE id = ? AND state = 'queued'");
      st->bind(1, now_seconds()).bind(2, *id).run();
    }
    auto row = get_run_on(db, *id);
    tx.commit();
    return row;
  });
}

bool Store::complete(const std::string& id, const Completion& c) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto slice = complete_locked(id, c);
    if (!slice) return false;
    tx.commit();
    bump_slice(*slice);
    return true;
  });
}

void Store::bump_slice(const std::pair<double, double>& slice) {
  std::lock_guard<std::mutex> g(generation_mu_);
  slice_generation_[slice] = ++generation_counter_;
}

std::uint64_t Store::slice_generation(double eps, double L) const {
  std::lock_guard<std::mutex> g(generation_mu_);
  auto it = slice_generation_.find({eps, L});
  return it == slice_generation_.end() ? 0 : it->second;
}

std::optional<std::pair<double, double>> Store::complete_locked(const std::string& id, const Completion& c) {
  auto& db = *writer_;
  std::int64_t seq = 0;
  double phi = 0, eps = 0, L = 0, shear_rate = 0;
  {
    auto st = db.prepare(
        "UPDATE runs SET state = 'done', finished_at = ?, cpu_seconds = ?, wall_seconds = ?, error = NULL, note = ? "
        "WHERE id = ? AND state = 'running' RETURNING seq, phi, eps, L, shear_rate");
    st->bind(1, now_seconds()).bind(2, c.cpu_seconds).bind(3, c.wall_seconds).bind(4, c.note).bind(5, id);
    if (!st->step()) return std::nullopt;
    seq = st->get_int(0);
    phi = st->get_double(1);
    eps = st->get_double(2);
    L = st->get_double(3);
    shear_rate = st->get_double(4);
    st->run();
  }
  {
    auto st = db.prepare(
        "INSERT OR REPLACE INTO results (run_seq, encoding, body, frame_encoding, frame, cosine_digest) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    st->bind(1, seq).bind(2, c.result.encoding).bind_blob(3, c.result.data.data(), c.result.data.size());
    if (c.frame) {
      st->bind(4, c.frame->encoding).bind_blob(5, c.frame->data.data(), c.frame->data.size());
    } else {
      st->bind_null(4).bind_null(5);
    }
    st->bind(6, c.cosine_digest);
    st->run();
  }
  for (int v = 0; v < kDigestVariants; ++v) {
    if (!c.digests[static_cast<std::size_t>(v)]) continue;
    auto st = db.prepare(
        "INSERT OR REPLACE INTO digests (variant, eps, L, phi, shear_rate, run_seq, body) VALUES (?, ?, ?, ?, ?, ?, ?)");
    st->bind(1, v).bind(2, eps).bind(3, L).bind(4, phi).bind(5, shear_rate).bind(6, seq).bind(
        7, *c.digests[static_cast<std::size_t>(v)]);
    st->run();
  }
  return std::make_pair(eps, L);
}

bool Store::fail(const std::string& id, const std::string& error, double cpu_seconds, double wall_seconds,
                 const std::optional<std::string>& note) {
  return with_writer([&](sql::Database& db) {
    auto st = db.prepare(
        "UPDATE runs SET state = 'failed', error = ?, finished_at = ?, cpu_seconds = ?, wall_seconds = ?, note = ? "
        "WHERE id = ? AND state = 'running'");
    st->bind(1, error).bind(2, now_seconds()).bind(3, cpu_seconds).bind(4, wall_seconds).bind(5, note).bind(6, id);
    st->run();
    return db.changes() > 0;
  });
}

bool Store::requeue(const std::string& id) {
  return with_writer([&](sql::Database& db) {
    auto st = db.prepare("UPDATE runs SET state = 'queued', started_at = NULL WHERE id = ? AND state = 'running'");
    st->bind(1, id).run();
    return db.changes() > 0;
  });
}

bool Store::unclaim(const std::string& id) {
  return with_writer([&](sql::Database& db) {
    auto st = db.prepare(
        "UPDATE runs SET state = 'queued', started_at = NULL, attempts = max(attempts - 1, 0) "
        "WHERE id = ? AND state = 'running'");
    st->bind(1, id).run();
    return db.changes() > 0;
  });
}

void Store::check_writable() {
  with_writer([&](sql::Database& db) {
    auto st = db.prepare("INSERT OR REPLACE INTO meta (key, value) VALUES ('write_checked_at', ?)");
    st->bind(1, iso8601(now_seconds())).run();
    return true;
  });
}

TransitionOutcome Store::transition(const std::string& id, std::initializer_list<RunState> from,
                                     const std::function<void(sql::Database&, const RunRow&)>& update) {
  return with_writer([&](sql::Database& db) {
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

TransitionOutcome Store::cancel(const std::string& id) {
  return transition(id, {RunState::Queued, RunState::Running}, [&](sql::Database& db, const RunRow& row) {
    auto st = db.prepare("UPDATE runs SET state = 'cancelled', finished_at = ? WHERE seq = ?");
    st->bind(1, now_seconds()).bind(2, row.seq).run();
  });
}

TransitionOutcome Store::retry(const std::string& id) {
  return transition(id, {RunState::Failed, RunState::Cancelled}, [&](sql::Database& db, const RunRow& row) {
    auto st = db.prepare(
        "UPDATE runs SET state = 'queued', queue_order = ?, started_at = NULL, finished_at = NULL, cpu_seconds = NULL, "
        "wall_seconds = NULL, error = NULL, attempts = 0 WHERE seq = ?");
    st->bind(1, next_queue_order_++).bind(2, row.seq).run();
  });
}

std::pair<int, int> Store::recover_interrupted() {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    int failed = 0, requeued = 0;
    {
      auto st = db.prepare(
          "UPDATE runs SET state = 'failed', finished_at = ?, error = 'interrupted ' || attempts || "
          "' times (the daemon stopped while it ran); retry with POST /v1/runs/{id}/retry' "
          "WHERE state = 'running' AND attempts >= ?");
      st->bind(1, now_seconds()).bind(2, options_.max_attempts).run();
      failed = db.changes();
    }
    {
      auto st = db.prepare("UPDATE runs SET state = 'queued', started_at = NULL WHERE state = 'running'");
      st->run();
      requeued = db.changes();
    }
    tx.commit();
    return std::make_pair(requeued, failed);
  });
}

// --- studies ---

namespace {

constexpr const char* kStudyColumns =
    "SELECT seq, id, request, state, reason, created_at, updated_at, progress FROM studies ";

StudyRow read_study(const sql::Statement& st) {
  StudyRow s;
  s.seq = st.get_int(0);
  s.id = st.get_text(1);
  s.request = nlohmann::json::parse(st.get_text(2));
  s.state = st.get_text(3);
  s.reason = st.get_text(4);
  s.created_at = st.get_double(5);
  s.updated_at = st.get_double(6);
  s.progress = nlohmann::json::parse(st.get_text(7));
  return s;
}

std::optional<StudyRow> study_on(sql::Database& db, const std::string& id) {
  auto st = db.prepare(std::string(kStudyColumns) + "WHERE id = ?");
  st->bind(1, id);
  if (!st->step()) return std::nullopt;
  return read_study(*st);
}

}  // namespace

std::pair<StudyRow, std::vector<SubmitOutcome>> Store::create_study(const nlohmann::json& request,
                                                                    const nlohmann::json& progress,
                                                                    const std::vector<RunSpec>& specs, int priority) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    const double now = now_seconds();
    auto st = db.prepare(
        "INSERT INTO studies (id, request, state, created_at, updated_at, progress) "
        "VALUES ('st' || (SELECT COALESCE(MAX(seq), 0) + 1 FROM studies), ?, 'running', ?, ?, ?) RETURNING id");
    st->bind(1, request.dump()).bind(2, now).bind(3, now).bind(4, progress.dump());
    st->step();
    const std::string id = st->get_text(0);
    st->reset();
    std::vector<SubmitOutcome> runs;
    int position = 0;
    for (const auto& spec : specs) {
      auto r = submit_locked(spec, priority, now);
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

std::optional<std::vector<SubmitOutcome>> Store::add_study_runs(const std::string& id,
                                                                const std::vector<RunSpec>& specs, int priority,
                                                                const nlohmann::json& progress,
                                                                const std::vector<std::optional<std::string>>& parents) {
  if (!parents.empty() && parents.size() != specs.size())
    throw std::invalid_argument("add_study_runs: one parent per spec, or none");
  return with_writer([&](sql::Database& db) -> std::optional<std::vector<SubmitOutcome>> {
    sql::Transaction tx(db);
    auto study = study_on(db, id);
    if (!study || study->state != "running") return std::nullopt;
    const double now = now_seconds();
    std::int64_t position = 0;
    {
      auto st = db.prepare("SELECT COALESCE(MAX(position), -1) + 1 FROM study_runs WHERE study_seq = ?");
      st->bind(1, study->seq);
      if (st->step()) position = st->get_int(0);
    }
    std::vector<SubmitOutcome> runs;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const std::string* parent = !parents.empty() && parents[i] ? &*parents[i] : nullptr;
      auto r = submit_locked(specs[i], priority, now, parent);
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

bool Store::update_study(const std::string& id, const std::string& state, const std::string& reason,
                         const nlohmann::json& progress) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    auto st = db.prepare(
        "UPDATE studies SET state = ?, reason = ?, progress = ?, updated_at = ? WHERE id = ? AND state = 'running'");
    st->bind(1, state).bind(2, reason).bind(3, progress.dump()).bind(4, now_seconds()).bind(5, id).run();
    const bool changed = db.changes() > 0;
    tx.commit();
    return changed;
  });
}

std::optional<StudyRow> Store::get_study(const std::string& id) {
  return with_reader([&](sql::Database& db) { return study_on(db, id); });
}

std::vector<StudyRow> Store::list_studies(std::int64_t after_seq, int limit) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(std::string(kStudyColumns) + "WHERE seq > ? ORDER BY seq LIMIT ?");
    st->bind(1, after_seq).bind(2, limit);
    std::vector<StudyRow> out;
    while (st->step()) out.push_back(read_study(*st));
    return out;
  });
}

std::vector<std::string> Store::running_studies() {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare("SELECT id FROM studies WHERE state = 'running' ORDER BY seq");
    std::vector<std::string> out;
    while (st->step()) out.push_back(st->get_text(0));
    return out;
  });
}

std::vector<RunRow> Store::study_runs(const std::string& id) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(std::string(kRunColumns) +
                         "JOIN study_runs x ON x.run_seq = r.seq JOIN studies t ON t.seq = x.study_seq "
                         "WHERE t.id = ? ORDER BY x.position");
    st->bind(1, id);
    std::vector<RunRow> out;
    while (st->step()) out.push_back(read_run(*st));
    return out;
  });
}

bool Store::run_shared(const std::string& run_id, const std::string& study_id) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(
        "SELECT EXISTS (SELECT 1 FROM sweep_runs x JOIN runs r ON r.seq = x.run_seq WHERE r.id = ?1) OR "
        "EXISTS (SELECT 1 FROM study_runs x JOIN runs r ON r.seq = x.run_seq JOIN studies t ON t.seq = x.study_seq "
        "WHERE r.id = ?1 AND t.id <> ?2)");
    st->bind(1, run_id).bind(2, study_id);
    return st->step() && st->get_int(0) != 0;
  });
}

}  // namespace wetgran::server
