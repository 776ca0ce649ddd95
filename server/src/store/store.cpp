#include "store/store.h"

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

#include "daemon/clock.h"
#include "store/sqlite.h"
#include "store/store_schema.h"

namespace wetgran::server {

struct Store::Reader {
  std::mutex mu;
  std::unique_ptr<sql::Database> db;
};

namespace {

constexpr const char* kRunColumns =
    "SELECT r.seq AS seq, r.id AS id, r.state AS state, r.priority AS priority, r.params AS params, "
    "r.created_at AS created_at, r.started_at AS started_at, r.finished_at AS finished_at, "
    "r.cpu_seconds AS cpu_seconds, r.wall_seconds AS wall_seconds, r.error AS error, r.attempts AS attempts, "
    "(SELECT group_concat(s.id, ',') FROM sweep_runs sr JOIN sweeps s ON s.seq = sr.sweep_seq "
    "WHERE sr.run_seq = r.seq) AS sweeps, r.protocol AS protocol, r.parent AS parent, r.note AS note FROM runs r ";

// The enum value a stored name stands for; a name outside the enum's table is a damaged row, reported with
// the table, the row's seq and the name (never read as some default).
template <class Names>
auto stored_enum(const Names& names, const sql::Row& row, const char* table, const char* column) {
  const std::string name = row.text(column);
  if (auto v = names.find(name)) return *v;
  throw StoreError(StoreError::Kind::Corrupt, std::string("store row ") + table + " seq " +
                                                  std::to_string(row.integer("seq")) + ": unknown " +
                                                  std::string(names.kind()) + " '" + name + "' in column " + column +
                                                  " (allowed: " + names.allowed() + ")");
}

// The run state a count of `what` is grouped by (column "state"); an unknown name is reported as stored_enum does,
// with the rows' count instead of a seq.
std::string counted_state(const sql::Row& row, const std::string& what) {
  std::string name = row.text("state");
  if (!kRunStateNames.find(name))
    throw StoreError(StoreError::Kind::Corrupt, "store rows " + what + ": " + std::to_string(row.integer("n")) +
                                                    " with unknown run state '" + name + "' (allowed: " +
                                                    kRunStateNames.allowed() + ")");
  return name;
}

RunRow read_run(const sql::Statement& st) {
  const sql::Row row(st);
  RunRow r;
  r.seq = row.integer("seq");
  r.id = row.text("id");
  r.state = stored_enum(kRunStateNames, row, "runs", "state");
  r.priority = static_cast<int>(row.integer("priority"));
  r.params = nlohmann::json::parse(row.text("params"));
  r.created_at = row.real("created_at");
  r.started_at = row.opt_real("started_at");
  r.finished_at = row.opt_real("finished_at");
  r.cpu_seconds = row.opt_real("cpu_seconds");
  r.wall_seconds = row.opt_real("wall_seconds");
  r.error = row.text("error");
  r.attempts = static_cast<int>(row.integer("attempts"));
  if (auto sweeps = row.opt_text("sweeps")) {
    std::stringstream ss(*sweeps);
    for (std::string s; std::getline(ss, s, ',');) r.sweeps.push_back(s);
  }
  r.protocol = stored_enum(kProtocolNames, row, "runs", "protocol");
  r.parent = row.opt_text("parent");
  r.note = row.opt_text("note");
  return r;
}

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
    db.exec(store_migrations().at(static_cast<std::size_t>(v)).c_str());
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
      auto st = db.prepare("UPDATE runs SET state = ?, started_at = ?, attempts = 1 WHERE seq = ?");
      st->bind(1, to_string(RunState::Running)).bind(2, created_at).bind(3, out.run.seq).run();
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

std::optional<Blob> Store::result(const std::string& id) {
  return with_reader([&](sql::Database& db) { return read_blob(db, id, false); });
}
std::optional<Blob> Store::frame(const std::string& id) {
  return with_reader([&](sql::Database& db) { return read_blob(db, id, true); });
}

std::optional<BlobRef> Store::blob_ref(const std::string& id, bool frame) {
  return with_reader([&](sql::Database& db) -> std::optional<BlobRef> {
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

std::string Store::read_piece(const BlobRef& ref, std::int64_t offset, std::size_t n) {
  return with_reader([&](sql::Database& db) {
    sql::Transaction tx(db, false);  // the state check and the read see one snapshot
    {
      auto st = db.prepare("SELECT state = ? FROM runs WHERE seq = ? AND id = ?");
      st->bind(1, to_string(RunState::Done)).bind(2, ref.run_seq).bind(3, ref.run_id);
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
    for (const auto& name : kRunStateNames.names()) out[name] = 0;
    auto st = db.prepare("SELECT state, count(*) AS n FROM runs GROUP BY state");
    while (st->step()) {
      const sql::Row row(*st);
      out[counted_state(row, "runs")] = static_cast<int>(row.integer("n"));
    }
    return out;
  });
}

std::vector<DigestRow> Store::digests(int variant, double eps, double L, std::optional<double> phi) {
  return with_reader([&](sql::Database& db) {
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

std::vector<std::pair<std::string, double>> Store::done_runs(double eps, double L, std::optional<double> phi) {
  return with_reader([&](sql::Database& db) {
    auto st = db.prepare(phi ? "SELECT id, phi FROM runs WHERE eps = ?1 AND L = ?2 AND phi = ?3 AND state = ?4 "
                               "AND protocol = ?5 ORDER BY phi, shear_rate, seq"
                             : "SELECT id, phi FROM runs WHERE eps = ?1 AND L = ?2 AND state = ?4 "
                               "AND protocol = ?5 ORDER BY phi, shear_rate, seq");
    st->bind(1, eps).bind(2, L).bind(4, to_string(RunState::Done)).bind(5, to_string(Protocol::Shear));
    if (phi) st->bind(3, *phi);
    std::vector<std::pair<std::string, double>> out;
    while (st->step()) {
      const sql::Row row(*st);
      out.emplace_back(row.text("id"), row.real("phi"));
    }
    return out;
  });
}

std::vector<CosineDigestRow> Store::cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                                   std::optional<double> L) {
  // The WHERE clause is chosen from fixed fragments; every value is a bound parameter.
  std::string sqltext =
      "SELECT r.id AS id, r.phi AS phi, r.eps AS eps, r.L AS L, x.cosine_digest AS digest FROM runs r "
      "JOIN results x ON x.run_seq = r.seq WHERE r.protocol = ?4 AND r.state = ?5 AND x.cosine_digest IS NOT NULL";
  if (phi) sqltext += " AND r.phi = ?1";
  if (eps) sqltext += " AND r.eps = ?2";
  if (L) sqltext += " AND r.L = ?3";
  sqltext += " ORDER BY r.eps, r.L, r.phi, r.seq";
  return with_reader([&](sql::Database& db) {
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

std::vector<PendingCount> Store::pending(RunFilter f) {
  f.state.reset();
  f.protocol = Protocol::Shear;
  const std::string sqltext =
      "SELECT r.phi AS phi, r.shear_rate AS shear_rate, sum(r.state = ?12) AS queued, sum(r.state = ?13) AS running "
      "FROM runs r " +
      run_filter_sql(f) + " AND r.state IN (?12, ?13) GROUP BY r.phi, r.shear_rate " +
      "ORDER BY r.phi, r.shear_rate LIMIT ?8";
  return with_reader([&](sql::Database& db) {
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

std::optional<RunRow> Store::claim_next() {
  return claim_next_if([](const RunRow&) { return ClaimDecision::Claim; });
}

std::optional<RunRow> Store::claim_next_if(const std::function<ClaimDecision(const RunRow&)>& decide) {
  return with_writer([&](sql::Database& db) -> std::optional<RunRow> {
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
        "UPDATE runs SET state = ?1, finished_at = ?2, cpu_seconds = ?3, wall_seconds = ?4, error = NULL, note = ?5 "
        "WHERE id = ?6 AND state = ?7 RETURNING seq, phi, eps, L, shear_rate");
    st->bind(1, to_string(RunState::Done)).bind(2, now_seconds()).bind(3, c.cpu_seconds).bind(4, c.wall_seconds);
    st->bind(5, c.note).bind(6, id).bind(7, to_string(RunState::Running));
    if (!st->step()) return std::nullopt;
    const sql::Row row(*st);
    seq = row.integer("seq");
    phi = row.real("phi");
    eps = row.real("eps");
    L = row.real("L");
    shear_rate = row.real("shear_rate");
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
        "UPDATE runs SET state = ?1, error = ?2, finished_at = ?3, cpu_seconds = ?4, wall_seconds = ?5, note = ?6 "
        "WHERE id = ?7 AND state = ?8");
    st->bind(1, to_string(RunState::Failed)).bind(2, error).bind(3, now_seconds()).bind(4, cpu_seconds);
    st->bind(5, wall_seconds).bind(6, note).bind(7, id).bind(8, to_string(RunState::Running));
    st->run();
    return db.changes() > 0;
  });
}

bool Store::requeue(const std::string& id) {
  return with_writer([&](sql::Database& db) {
    auto st = db.prepare("UPDATE runs SET state = ?1, started_at = NULL WHERE id = ?2 AND state = ?3");
    st->bind(1, to_string(RunState::Queued)).bind(2, id).bind(3, to_string(RunState::Running)).run();
    return db.changes() > 0;
  });
}

bool Store::unclaim(const std::string& id) {
  return with_writer([&](sql::Database& db) {
    auto st = db.prepare(
        "UPDATE runs SET state = ?1, started_at = NULL, attempts = max(attempts - 1, 0) WHERE id = ?2 AND state = ?3");
    st->bind(1, to_string(RunState::Queued)).bind(2, id).bind(3, to_string(RunState::Running)).run();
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
    auto st = db.prepare("UPDATE runs SET state = ?, finished_at = ? WHERE seq = ?");
    st->bind(1, to_string(RunState::Cancelled)).bind(2, now_seconds()).bind(3, row.seq).run();
  });
}

TransitionOutcome Store::retry(const std::string& id) {
  return transition(id, {RunState::Failed, RunState::Cancelled}, [&](sql::Database& db, const RunRow& row) {
    auto st = db.prepare(
        "UPDATE runs SET state = ?, queue_order = ?, started_at = NULL, finished_at = NULL, cpu_seconds = NULL, "
        "wall_seconds = NULL, error = NULL, attempts = 0 WHERE seq = ?");
    st->bind(1, to_string(RunState::Queued)).bind(2, next_queue_order_++).bind(3, row.seq).run();
  });
}

std::pair<int, int> Store::recover_interrupted() {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    int failed = 0, requeued = 0;
    {
      auto st = db.prepare(
          "UPDATE runs SET state = ?1, finished_at = ?2, error = 'interrupted ' || attempts || "
          "' times (the daemon stopped while it ran); retry with POST /v1/runs/{id}/retry' "
          "WHERE state = ?3 AND attempts >= ?4");
      st->bind(1, to_string(RunState::Failed)).bind(2, now_seconds()).bind(3, to_string(RunState::Running));
      st->bind(4, options_.max_attempts).run();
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

// --- studies ---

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

std::pair<StudyRow, std::vector<SubmitOutcome>> Store::create_study(const nlohmann::json& request,
                                                                    const nlohmann::json& progress,
                                                                    const std::vector<RunSpec>& specs, int priority) {
  return with_writer([&](sql::Database& db) {
    sql::Transaction tx(db);
    const double now = now_seconds();
    auto st = db.prepare(
        "INSERT INTO studies (id, request, state, created_at, updated_at, progress) "
        "VALUES ('st' || (SELECT COALESCE(MAX(seq), 0) + 1 FROM studies), ?, ?, ?, ?, ?) RETURNING id");
    st->bind(1, request.dump()).bind(2, to_string(StudyState::Running)).bind(3, now).bind(4, now);
    st->bind(5, progress.dump());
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
    if (!study || study->state != StudyState::Running) return std::nullopt;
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

bool Store::update_study(const std::string& id, StudyState state, const std::string& reason,
                         const nlohmann::json& progress) {
  return with_writer([&](sql::Database& db) {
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
    auto st = db.prepare("SELECT id FROM studies WHERE state = ? ORDER BY seq");
    st->bind(1, to_string(StudyState::Running));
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
