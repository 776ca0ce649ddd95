#include "store/store_connection.h"

#include <sqlite3.h>

#include <algorithm>

namespace wetgran::server {

StoreConnection::StoreConnection(std::unique_ptr<sql::Database> writer, const std::string& path, int readers)
    : writer_(std::move(writer)) {
  for (int i = 0; i < std::max(1, readers); ++i) {
    auto r = std::make_unique<Reader>();
    r->db = std::make_unique<sql::Database>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
    r->db->exec("PRAGMA foreign_keys = ON");
    readers_.push_back(std::move(r));
  }
}

StoreConnection::~StoreConnection() {
  readers_.clear();
  if (writer_) {
    try {
      writer_->exec("PRAGMA optimize");
    } catch (...) {
    }
  }
  writer_.reset();
}

}  // namespace wetgran::server
