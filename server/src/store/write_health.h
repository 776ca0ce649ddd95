// WriteHealth: whether writes to the store succeed now. The first write that fails with a storage fault
// (disk full, I/O error, read-only, locked) starts an episode of failing writes (fault_episode.h); the next
// write that changes the store ends it. The start (with SQLite's message) and the end are logged once each.
#pragma once

#include "daemon/fault_episode.h"
#include "store/store_error.h"

namespace wetgran::server {

class WriteHealth {
 public:
  void failed(const StoreError& e);
  void succeeded();
  // The reason is store_fault_reason of the latest failure's kind.
  FaultEpisode state() const { return episodes_.state(); }

 private:
  FaultEpisodes episodes_;
};

}  // namespace wetgran::server
