// WriteHealth: whether writes to the store succeed now. The first write that fails with a storage fault
// (disk full, I/O error, read-only, locked) starts an episode of failing writes; the next write that
// changes the store ends it. Each start and end is logged once (the start with SQLite's message), so a
// fault that lasts never floods the log. Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include "store_error.h"

namespace wetgran::server {

struct WriteState {
  bool failing = false;
  // Of the episode, when failing:
  StoreError::Kind kind = StoreError::Kind::Internal;  // of the latest failure
  std::string reason;                                   // store_fault_reason(kind)
  double since = 0;                                     // Unix seconds of its first failure
  std::uint64_t failures = 0;                           // failed writes so far
};

class WriteHealth {
 public:
  void failed(const StoreError& e);
  void succeeded();
  WriteState state() const;

 private:
  mutable std::mutex mu_;
  WriteState state_;
};

}  // namespace wetgran::server
