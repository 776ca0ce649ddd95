// The columns of a run row as every part of the store selects them (runs, and the runs of a sweep or a study),
// and the RunRow read from them by column name.
#pragma once

#include "store/run_record.h"
#include "store/sqlite.h"

namespace wetgran::server {

// SELECT ... FROM runs r, the table aliased r; a query appends its joins and WHERE clause.
extern const char* const kRunColumns;

// The run of the statement's current row (selected with kRunColumns). Throws StoreError (Corrupt) for an
// unknown state or protocol name.
RunRow read_run(const sql::Statement& st);

}  // namespace wetgran::server
