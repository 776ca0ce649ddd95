#include "store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "daemon/clock.h"
#include "store/sqlite.h"
#include "store/store_connection.h"
#include "store/store_schema.h"

namespace wetgran::server {

Store::Store(const std::string& path, StoreOptions options) : path_(path), options_(options) {
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
  if (options_.create) flags |= SQLITE_OPEN_CREATE;
  std::unique_ptr<sql::Database> writer;
  try {
    writer = std::make_unique<sql::Database>(path, flags);
  } catch (const sql::Error& e) {
    throw StoreError(StoreError::Kind::CannotOpen, std::string("cannot open store: ") + e.what());
  }
  lock_file();
  open_schema(*writer);
  if (options_.max_pages > 0) {
    const std::string pragma = "PRAGMA max_page_count = " + std::to_string(options_.max_pages);
    writer->exec(pragma.c_str());  // an integer formatted by us: PRAGMA takes no bound parameters
  }
  conn_ = std::make_unique<StoreConnection>(std::move(writer), path, options_.readers);
  digests_ = std::make_unique<DigestRows>(*conn_);
  blobs_ = std::make_unique<ResultBlobs>(*conn_);
  try {
    runs_ = std::make_unique<RunRows>(*conn_, *digests_, options_.max_attempts);
  } catch (const sql::Error& e) {
    throw StoreError(e.storage_fault() ? e.kind() : StoreError::Kind::Corrupt,
                     "cannot prepare store " + path_ + ": " + e.what());
  }
  sweeps_ = std::make_unique<SweepRows>(*conn_, *runs_);
  studies_ = std::make_unique<StudyRows>(*conn_, *runs_);
}

Store::~Store() {
  studies_.reset();
  sweeps_.reset();
  runs_.reset();
  blobs_.reset();
  digests_.reset();
  conn_.reset();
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

void Store::open_schema(sql::Database& db) {
  std::int64_t app_id = 0, version = 0, tables = 0;
  try {
    {
      auto st = db.prepare("PRAGMA application_id");
      if (st->step()) app_id = sql::Row(*st).integer("application_id");
    }
    {
      auto st = db.prepare("PRAGMA user_version");
      if (st->step()) version = sql::Row(*st).integer("user_version");
    }
    {
      auto st = db.prepare("SELECT count(*) AS n FROM sqlite_schema");
      if (st->step()) tables = sql::Row(*st).integer("n");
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
    if (version < kSchemaVersion) migrate(db, static_cast<int>(version));
    db.exec("PRAGMA quick_check");
  } catch (const sql::Error& e) {
    throw StoreError(e.storage_fault() ? e.kind() : StoreError::Kind::Corrupt,
                     "cannot prepare store " + path_ + ": " + e.what());
  }
}

void Store::migrate(sql::Database& db, int from) {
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
  auto st = conn_->writer().prepare("PRAGMA user_version");
  return st->step() ? static_cast<int>(sql::Row(*st).integer("user_version")) : 0;
}

FaultEpisode Store::write_state() const { return conn_->health().state(); }

void Store::check_writable() {
  conn_->with_writer([&](sql::Database& db) {
    auto st = db.prepare("INSERT OR REPLACE INTO meta (key, value) VALUES ('write_checked_at', ?)");
    st->bind(1, iso8601(now_seconds())).run();
    return true;
  });
}

}  // namespace wetgran::server
