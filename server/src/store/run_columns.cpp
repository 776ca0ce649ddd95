#include "store/run_columns.h"

#include <sstream>

#include "store/stored_enum.h"

namespace wetgran::server {

const char* const kRunColumns =
    "SELECT r.seq AS seq, r.id AS id, r.state AS state, r.priority AS priority, r.params AS params, "
    "r.created_at AS created_at, r.started_at AS started_at, r.finished_at AS finished_at, "
    "r.cpu_seconds AS cpu_seconds, r.wall_seconds AS wall_seconds, r.error AS error, r.attempts AS attempts, "
    "(SELECT group_concat(s.id, ',') FROM sweep_runs sr JOIN sweeps s ON s.seq = sr.sweep_seq "
    "WHERE sr.run_seq = r.seq) AS sweeps, r.protocol AS protocol, r.parent AS parent, r.note AS note FROM runs r ";

RunRow read_run(const sql::Statement& st) {
  const sql::Row row(st);
  RunRow r;
  r.seq = row.integer("seq");
  r.id = row.text("id");
  r.state = stored_enum(kRunStateNames, row, "runs", "state");
  r.priority = static_cast<int>(row.integer("priority"));
  r.params = nlohmann::json::parse(row.text("params"));
  r.created_at = row.real("created_at");
  r.started_at = row.opt_real("started_at");
  r.finished_at = row.opt_real("finished_at");
  r.cpu_seconds = row.opt_real("cpu_seconds");
  r.wall_seconds = row.opt_real("wall_seconds");
  r.error = row.text("error");
  r.attempts = static_cast<int>(row.integer("attempts"));
  if (auto sweeps = row.opt_text("sweeps")) {
    std::stringstream ss(*sweeps);
    for (std::string s; std::getline(ss, s, ',');) r.sweeps.push_back(s);
  }
  r.protocol = stored_enum(kProtocolNames, row, "runs", "protocol");
  r.parent = row.opt_text("parent");
  r.note = row.opt_text("note");
  return r;
}

}  // namespace wetgran::server
