// Thin RAII layer over the SQLite C API: a connection with a cache of prepared statements, bound
// parameters only (no SQL is ever built from values), and a scoped transaction.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "store/store_error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace wetgran::server::sql {

// An SQLite call failed. Its StoreError kind follows from the result code (kind_of below).
class Error : public StoreError {
 public:
  Error(int code, const std::string& what) : StoreError(kind_of(code), what), code_(code) {}
  int code() const { return code_; }  // SQLite primary result code (SQLITE_BUSY, SQLITE_NOTADB, ...)
  // SQLITE_FULL -> Full, SQLITE_IOERR/CANTOPEN/PROTOCOL -> IoError, SQLITE_READONLY/PERM -> ReadOnly,
  // SQLITE_BUSY/LOCKED -> Busy, SQLITE_CORRUPT/NOTADB -> Corrupt, anything else -> Internal.
  static StoreError::Kind kind_of(int code);

 private:
  int code_;
};

class Statement;

// A borrowed cached statement; resets it (ending its implicit read transaction) when it goes out of scope.
class Stmt {
 public:
  explicit Stmt(Statement& s) : s_(&s) {}
  Stmt(Stmt&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt();
  Statement* operator->() const { return s_; }
  Statement& operator*() const { return *s_; }

 private:
  Statement* s_;
};

// One connection. Not thread-safe: the Store guards each connection with its own mutex.
class Database {
 public:
  // flags: SQLITE_OPEN_* ; throws Error.
  Database(const std::string& path, int flags);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const char* sql);  // for schema and pragmas only (no values)
  // A cached prepared statement for this SQL text, reset and with bindings cleared.
  Stmt prepare(std::string_view sql);
  int changes() const;
  std::int64_t total_changes() const;  // rows changed by this connection since it was opened
  // Bytes [offset, offset + n) of the BLOB in `column` of the row `rowid` of `table`, read with incremental
  // blob I/O (only the pages holding that range are read, not the whole value), and the BLOB's whole size
  // in `size`. Fewer than n bytes at its end. Throws Error (SQLITE_ERROR: no such row or a NULL value).
  std::string read_blob_range(const char* table, const char* column, std::int64_t rowid, std::int64_t offset,
                              std::size_t n, std::int64_t& size);
  sqlite3* handle() { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache_;
};

class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& reset();  // reset and clear bindings
  void rewind();       // reset only (ends the statement's implicit transaction)
  // Bind by 1-based index.
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, std::string_view text);
  Statement& bind(int i, const char* text) { return bind(i, std::string_view(text)); }
  Statement& bind(int i, const std::string& text) { return bind(i, std::string_view(text)); }
  Statement& bind_blob(int i, const void* data, std::size_t size);
  Statement& bind_null(int i);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  bool step();  // true: a row is available; false: done. Throws Error.
  void run() { while (step()) {} }  // execute to completion

  bool is_null(int col) const;
  std::int64_t get_int(int col) const;
  double get_double(int col) const;
  std::string get_text(int col) const;
  std::vector<unsigned char> get_blob(int col) const;
  std::optional<double> get_opt_double(int col) const;
  // The 0-based index of the result column called `name` (the name its SELECT gives it with AS); throws
  // Error (SQLITE_RANGE) naming the column and the statement when there is none.
  int column(std::string_view name) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// The current row of a statement, its columns read by name: row.text("state"). A column's name is the one
// its SELECT gives it: AS for an expression or a column of a join, else the column's own name.
class Row {
 public:
  explicit Row(const Statement& st) : st_(st) {}
  bool is_null(std::string_view name) const { return st_.is_null(st_.column(name)); }
  std::int64_t integer(std::string_view name) const { return st_.get_int(st_.column(name)); }
  double real(std::string_view name) const { return st_.get_double(st_.column(name)); }
  std::string text(std::string_view name) const { return st_.get_text(st_.column(name)); }
  std::vector<unsigned char> blob(std::string_view name) const { return st_.get_blob(st_.column(name)); }
  std::optional<double> opt_real(std::string_view name) const { return st_.get_opt_double(st_.column(name)); }
  std::optional<std::string> opt_text(std::string_view name) const {
    const int i = st_.column(name);
    return st_.is_null(i) ? std::nullopt : std::optional<std::string>(st_.get_text(i));
  }

 private:
  const Statement& st_;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back if not committed.
class Transaction {
 public:
  explicit Transaction(Database& db, bool immediate = true);
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace wetgran::server::sql
