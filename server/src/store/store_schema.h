// The store's schema: the SQL of each migration step, schema version v to v + 1 (v = 0: an empty file).
// The names of states and protocols in it (the CHECK constraints on the state columns, the queue's partial
// index, the protocol default) come from the enums' names tables, written as SQL string literals. A store
// keeps the CHECK constraints it was created with: a new state name needs a migration step that rebuilds
// the table.
#pragma once

#include <string>
#include <vector>

namespace wetgran::server {

// store_migrations()[v] migrates a store at schema version v to v + 1; its size is the current version.
const std::vector<std::string>& store_migrations();

}  // namespace wetgran::server
