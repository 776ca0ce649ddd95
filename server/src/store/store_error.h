// StoreError: why the store could not be opened, or why one operation on it failed. The kind comes from
// the SQLite result code (sql::Error in sqlite.h is a StoreError) or from the store's own checks at open.
#pragma once

#include <stdexcept>
#include <string>

namespace wetgran::server {

class StoreError : public std::runtime_error {
 public:
  enum class Kind {
    // Opening: the message says why and what to do.
    CannotOpen,    // the file cannot be opened or created
    NotADatabase,  // not an SQLite file
    NotOurs,       // SQLite, but not a wetgran store
    TooNew,        // a newer schema version than this wgserverd
    Locked,        // another wgserverd holds the store
    Corrupt,       // the file is damaged (SQLITE_CORRUPT, SQLITE_NOTADB after open)
    // Storage faults: the operation wrote nothing (its transaction was rolled back) and the same operation
    // may succeed once the fault has passed.
    Full,      // disk full (SQLITE_FULL)
    IoError,   // the disk failed a read or write (SQLITE_IOERR, SQLITE_CANTOPEN of a journal file)
    ReadOnly,  // the file or its file system became read-only (SQLITE_READONLY, SQLITE_PERM)
    Busy,      // another process holds a lock on the file (SQLITE_BUSY, SQLITE_LOCKED)
    // Anything else SQLite reports (constraint, misuse, out of memory): a bug, not a state of the disk.
    Internal,
  };
  StoreError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }
  // Full, IoError, ReadOnly or Busy.
  bool storage_fault() const { return is_storage_fault(kind_); }

  static bool is_storage_fault(Kind k) {
    return k == Kind::Full || k == Kind::IoError || k == Kind::ReadOnly || k == Kind::Busy;
  }

 private:
  Kind kind_;
};

// A short reason without SQLite's text, for API answers, logs and the health document.
inline const char* store_fault_reason(StoreError::Kind kind) {
  switch (kind) {
    case StoreError::Kind::Full: return "disk full";
    case StoreError::Kind::IoError: return "I/O error";
    case StoreError::Kind::ReadOnly: return "read-only";
    case StoreError::Kind::Busy: return "locked by another process";
    case StoreError::Kind::Corrupt: return "damaged";
    case StoreError::Kind::Internal: return "internal error";
    default: return "cannot be used";
  }
}

}  // namespace wetgran::server
