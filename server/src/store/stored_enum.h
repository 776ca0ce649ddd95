// An enum stored by name (run states, study states, protocols), read back from a row: a name outside the enum's
// names table is a damaged row, reported as StoreError::Kind::Corrupt with the table, the row and the name (never
// read as some default).
#pragma once

#include <string>

#include "store/sqlite.h"
#include "store/store_error.h"
#include "wetgran/run/run_state.h"

namespace wetgran::server {

// The enum value the name in `column` of the row stands for; the error names the row by its column "seq".
template <class Names>
auto stored_enum(const Names& names, const sql::Row& row, const char* table, const char* column) {
  const std::string name = row.text(column);
  if (auto v = names.find(name)) return *v;
  throw StoreError(StoreError::Kind::Corrupt, std::string("store row ") + table + " seq " +
                                                  std::to_string(row.integer("seq")) + ": unknown " +
                                                  std::string(names.kind()) + " '" + name + "' in column " + column +
                                                  " (allowed: " + names.allowed() + ")");
}

// The run state a count of `what` is grouped by (column "state", the count in column "n"); an unknown name is
// reported as stored_enum does, with the rows' count instead of a seq.
inline std::string counted_state(const sql::Row& row, const std::string& what) {
  std::string name = row.text("state");
  if (!wetgran::kRunStateNames.find(name))
    throw StoreError(StoreError::Kind::Corrupt, "store rows " + what + ": " + std::to_string(row.integer("n")) +
                                                    " with unknown run state '" + name + "' (allowed: " +
                                                    wetgran::kRunStateNames.allowed() + ")");
  return name;
}

}  // namespace wetgran::server
