#include "store/store_schema.h"

#include "store/run_record.h"
#include "studies/study_state.h"

namespace wetgran::server {
namespace {

// Schema version 1. Each later version appends one migration step to the list below.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) STRICT;
CREATE TABLE runs (
  seq          INTEGER PRIMARY KEY,
  id           TEXT NOT NULL UNIQUE,
  state        TEXT NOT NULL CHECK (state IN (@RUN_STATES@)),
  priority     INTEGER NOT NULL DEFAULT 0,
  queue_order  INTEGER NOT NULL,
  phi          REAL NOT NULL,
  eps          REAL NOT NULL,
  shear_rate   REAL NOT NULL,
  L            REAL NOT NULL,
  seed         INTEGER NOT NULL,
  params       TEXT NOT NULL,
  created_at   REAL NOT NULL,
  started_at   REAL,
  finished_at  REAL,
  cpu_seconds  REAL,
  wall_seconds REAL,
  error        TEXT,
  attempts     INTEGER NOT NULL DEFAULT 0
) STRICT;
CREATE INDEX runs_state_seq ON runs (state, seq);
CREATE INDEX runs_point ON runs (eps, L, phi, shear_rate, state);
CREATE INDEX runs_queue ON runs (priority DESC, queue_order) WHERE state = @QUEUED@;
CREATE TABLE results (
  run_seq        INTEGER PRIMARY KEY REFERENCES runs (seq) ON DELETE CASCADE,
  encoding       TEXT NOT NULL,
  body           BLOB NOT NULL,
  frame_encoding TEXT,
  frame          BLOB
) STRICT;
CREATE TABLE digests (
  variant    INTEGER NOT NULL,
  eps        REAL NOT NULL,
  L          REAL NOT NULL,
  phi        REAL NOT NULL,
  shear_rate REAL NOT NULL,
  run_seq    INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  body       TEXT NOT NULL,
  PRIMARY KEY (variant, eps, L, phi, shear_rate, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX digests_run ON digests (run_seq);
CREATE TABLE sweeps (
  seq             INTEGER PRIMARY KEY,
  id              TEXT NOT NULL UNIQUE,
  request         TEXT NOT NULL,
  created_at      REAL NOT NULL,
  idempotency_key TEXT UNIQUE,
  request_hash    TEXT NOT NULL
) STRICT;
CREATE TABLE sweep_runs (
  sweep_seq INTEGER NOT NULL REFERENCES sweeps (seq) ON DELETE CASCADE,
  run_seq   INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  position  INTEGER NOT NULL,
  PRIMARY KEY (sweep_seq, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX sweep_runs_run ON sweep_runs (run_seq);
)sql";

// Schema version 2: the protocol of every run (the runs of a version 1 store are all shear runs), and the
// column of a cosine run's digest (the critical-force analysis reads it; shear runs keep theirs in digests).
constexpr const char* kSchemaV2 = R"sql(
ALTER TABLE runs ADD COLUMN protocol TEXT NOT NULL DEFAULT @SHEAR@;
ALTER TABLE results ADD COLUMN cosine_digest TEXT;
CREATE INDEX runs_protocol_point ON runs (protocol, eps, L, phi, state);
)sql";

// Schema version 3, studies (docs/api.md, Studies): a study's request, its state and what its planner last wrote (estimate,
// decisions, history), and the runs it submitted (shared with sweeps and other studies by run identity).
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE studies (
  seq        INTEGER PRIMARY KEY,
  id         TEXT NOT NULL UNIQUE,
  request    TEXT NOT NULL,
  state      TEXT NOT NULL CHECK (state IN (@STUDY_STATES@)),
  reason     TEXT NOT NULL DEFAULT '',
  created_at REAL NOT NULL,
  updated_at REAL NOT NULL,
  progress   TEXT NOT NULL DEFAULT '{}'
) STRICT;
CREATE INDEX studies_state ON studies (state);
CREATE TABLE study_runs (
  study_seq INTEGER NOT NULL REFERENCES studies (seq) ON DELETE CASCADE,
  run_seq   INTEGER NOT NULL REFERENCES runs (seq) ON DELETE CASCADE,
  position  INTEGER NOT NULL,
  PRIMARY KEY (study_seq, run_seq)
) STRICT, WITHOUT ROWID;
CREATE INDEX study_runs_run ON study_runs (run_seq);
)sql";

// Schema version 4: the run a run extends (POST /v1/runs/{id}/extend), NULL for every other run.
constexpr const char* kSchemaV4 = R"sql(
ALTER TABLE runs ADD COLUMN parent TEXT;
)sql";

// Schema version 5: a note on the run's last computation (a checkpoint it could not use), NULL when none.
constexpr const char* kSchemaV5 = R"sql(
ALTER TABLE runs ADD COLUMN note TEXT;
)sql";

// A name as an SQL string literal (the names are plain lowercase words: nothing to escape).
std::string sql_literal(const char* name) {
  std::string out(1, '\'');
  out.append(name).push_back('\'');
  return out;
}

// Every name of the table as SQL literals separated by commas: the list of an IN (...) constraint.
template <class Names>
std::string sql_literals(const Names& names) {
  std::string out;
  for (const auto& e : names.entries()) {
    if (!out.empty()) out.push_back(',');
    out += sql_literal(e.name);
  }
  return out;
}

// The step's text with each @NAME@ replaced by its SQL.
std::string expand(std::string text) {
  const std::pair<const char*, std::string> words[] = {
      {"@RUN_STATES@", sql_literals(kRunStateNames)},
      {"@QUEUED@", sql_literal(to_string(RunState::Queued))},
      {"@SHEAR@", sql_literal(to_string(Protocol::Shear))},
      {"@STUDY_STATES@", sql_literals(kStudyStateNames)},
  };
  for (const auto& [word, sql] : words)
    for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + sql.size()))
      text.replace(at, std::string(word).size(), sql);
  return text;
}

}  // namespace

const std::vector<std::string>& store_migrations() {
  static const std::vector<std::string> steps = [] {
    std::vector<std::string> out;
    for (const char* step : {kSchemaV1, kSchemaV2, kSchemaV3, kSchemaV4, kSchemaV5}) out.push_back(expand(step));
    return out;
  }();
  return steps;
}

}  // namespace wetgran::server
