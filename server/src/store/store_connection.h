// The store's SQLite connections, shared by every part of the store (runs, result blobs, digests, sweeps,
// studies): one writer connection behind the write lock, which also keeps WriteHealth up to date, and a small
// pool of reader connections, each behind its own mutex. A part runs a read with with_reader and a write with
// with_writer; a write that spans several parts' tables runs their *_locked calls inside one with_writer and
// one transaction (sql::Transaction).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "store/sqlite.h"
#include "store/store_error.h"
#include "store/write_health.h"

namespace wetgran::server {

class StoreConnection {
 public:
  // Takes the writer connection (already opened, locked and migrated by Store) and opens `readers` reader
  // connections (at least one) on the same file. Throws StoreError.
  StoreConnection(std::unique_ptr<sql::Database> writer, const std::string& path, int readers);
  // Closes the readers, then the writer (after PRAGMA optimize).
  ~StoreConnection();
  StoreConnection(const StoreConnection&) = delete;
  StoreConnection& operator=(const StoreConnection&) = delete;

  // f(sql::Database&) on a free reader connection (or the next one, waiting for it).
  template <class F>
  auto with_reader(F&& f) {
    for (auto& r : readers_) {
      if (r->mu.try_lock()) {
        std::lock_guard<std::mutex> g(r->mu, std::adopt_lock);
        return f(*r->db);
      }
    }
    auto& r = *readers_[next_reader_++ % readers_.size()];
    std::lock_guard<std::mutex> g(r.mu);
    return f(*r.db);
  }

  // f(sql::Database&) on the writer connection with the write lock held; a write that changed the store ends a
  // failing episode of WriteHealth, a storage fault starts one.
  template <class F>
  auto with_writer(F&& f) {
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

  // The writer connection without the write lock: for reads of the writer's own state (schema version).
  sql::Database& writer() { return *writer_; }
  const WriteHealth& health() const { return health_; }

 private:
  struct Reader {
    std::mutex mu;
    std::unique_ptr<sql::Database> db;
  };

  std::mutex write_mu_;
  std::unique_ptr<sql::Database> writer_;
  std::vector<std::unique_ptr<Reader>> readers_;
  std::atomic<unsigned> next_reader_{0};
  WriteHealth health_;
};

}  // namespace wetgran::server
