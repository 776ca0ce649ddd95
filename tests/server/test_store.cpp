// The store on its own, and the daemon's refusal of stores it cannot use.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "daemon/daemon.h"
#include "store/ingest.h"
#include "store/store.h"
#include "test_support.h"
#include "tiny_disk.h"

using namespace wgtest;
using namespace wetgran::server;

namespace {

wetgran::RunSpec spec(int seed) { return wetgran::run_spec_from_json(tiny_run(seed)); }

void exec_sql(const std::string& db, const char* sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(h, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(h);
}

// A completion whose result does not fit in a page or two (random bytes do not compress).
Completion big_completion(int seed) {
  Completion c;
  std::string body(64 * 1024, '\0');
  std::uint64_t x = 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(seed + 1);
  for (auto& ch : body) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    ch = static_cast<char>(x);
  }
  c.result = Blob{"identity", body};
  return c;
}

template <class F>
StoreError::Kind thrown_kind(F&& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no StoreError";
  return StoreError::Kind::Internal;
}

}  // namespace

TEST(Store, QueueOrderIsPriorityThenFifo) {
  TempDir dir;
  Store s(dir.file("s.db"));
  s.runs().submit(spec(1), 0);
  s.runs().submit(spec(2), 5);
  s.runs().submit(spec(3), 0);
  s.runs().submit(spec(4), 5);
  std::vector<std::uint64_t> order;
  while (auto r = s.runs().claim_next()) order.push_back(r->params["seed"].get<std::uint64_t>());
  EXPECT_EQ(order, (std::vector<std::uint64_t>{2, 4, 1, 3}));
}

TEST(Store, ResultIsWrittenWithTheStateChangeOnly) {
  TempDir dir;
  Store s(dir.file("s.db"));
  auto a = s.runs().submit(spec(1), 0).run;
  Completion c;
  c.result = Blob{"identity", "{\"status\":\"ok\"}"};
  EXPECT_FALSE(s.runs().complete(a.id, c));  // not running: refused, nothing written
  EXPECT_FALSE(s.blobs().result(a.id));
  ASSERT_TRUE(s.runs().claim_next());
  EXPECT_TRUE(s.runs().cancel(a.id).status == Transition::Ok);
  EXPECT_FALSE(s.runs().complete(a.id, c));  // cancelled meanwhile: the late result is discarded
  EXPECT_FALSE(s.blobs().result(a.id));
  EXPECT_EQ(s.runs().submit(spec(1), 0).kind, SubmitKind::Requeued);
  ASSERT_TRUE(s.runs().claim_next());
  EXPECT_TRUE(s.runs().complete(a.id, c));
  ASSERT_TRUE(s.blobs().result(a.id));
  EXPECT_EQ(blob_text(*s.blobs().result(a.id)), "{\"status\":\"ok\"}");
  EXPECT_EQ(s.runs().get_run(a.id)->state, RunState::Done);
  EXPECT_EQ(s.runs().submit(spec(1), 0).kind, SubmitKind::Existing);
}

TEST(Store, RecoverInterruptedRequeuesThenFailsAfterMaxAttempts) {
  TempDir dir;
  StoreOptions o;
  o.max_attempts = 2;
  const std::string path = dir.file("s.db");
  std::string id;
  {
    Store s(path, o);
    id = s.runs().submit(spec(1), 0).run.id;
    s.runs().claim_next();
  }
  {
    Store s(path, o);
    EXPECT_EQ(s.runs().recover_interrupted(), std::make_pair(1, 0));
    EXPECT_EQ(s.runs().get_run(id)->state, RunState::Queued);
    s.runs().claim_next();  // attempt 2, interrupted again
  }
  Store s(path, o);
  EXPECT_EQ(s.runs().recover_interrupted(), std::make_pair(0, 1));
  EXPECT_EQ(s.runs().get_run(id)->state, RunState::Failed);
  EXPECT_NE(s.runs().get_run(id)->error.find("interrupted"), std::string::npos);
  EXPECT_EQ(s.runs().retry(id).status, Transition::Ok);
}

TEST(Store, SecondOpenOfTheSameFileIsRefused) {
  TempDir dir;
  Store s(dir.file("s.db"));
  try {
    Store t(dir.file("s.db"));
    FAIL() << "opened twice";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::Locked);
  }
}

TEST(StoreRefusal, DaemonExitsWithClearMessageOnForeignStores) {
  TempDir dir;
  {  // not SQLite at all
    std::ofstream(dir.file("text.db")) << "this is not a database, just some text that is long enough to be a header\n";
    Daemon d(dir, {}, "text.db");
    EXPECT_EQ(d.run_to_exit(), wetgran::kExitStore);
    EXPECT_NE(d.log().find("not an SQLite database"), std::string::npos) << d.log();
  }
  {  // SQLite, but someone else's
    exec_sql(dir.file("other.db"), "CREATE TABLE customers (id INTEGER PRIMARY KEY, name TEXT)");
    Daemon d(dir, {}, "other.db");
    EXPECT_EQ(d.run_to_exit(), wetgran::kExitStore);
    EXPECT_NE(d.log().find("not a wetgran store"), std::string::npos) << d.log();
  }
  {  // ours, from a newer wgserverd
    { Store s(dir.file("new.db")); }
    exec_sql(dir.file("new.db"), "PRAGMA user_version = 99");
    Daemon d(dir, {}, "new.db");
    EXPECT_EQ(d.run_to_exit(), wetgran::kExitStore);
    EXPECT_NE(d.log().find("newer"), std::string::npos) << d.log();
  }
  {  // a directory where the file should be
    std::filesystem::create_directory(dir.file("dir.db"));
    Daemon d(dir, {}, "dir.db");
    EXPECT_EQ(d.run_to_exit(), wetgran::kExitStore);
  }
  {  // in use by another daemon
    Daemon a(dir, {"--workers", "0"}, "busy.db");
    a.start();
    Daemon b(dir, {"--workers", "0"}, "busy.db");
    EXPECT_EQ(b.run_to_exit(), wetgran::kExitStore);
    EXPECT_NE(b.log().find("in use"), std::string::npos) << b.log();
  }
}

TEST(Store, AttemptsStartAgainWhenACancelledRunIsResubmittedOrAFailedOneRetried) {
  TempDir dir;
  Store s(dir.file("s.db"));
  const std::string id = s.runs().submit(spec(1), 0).run.id;
  for (int cycle = 0; cycle < 6; ++cycle) {
    auto claimed = s.runs().claim_next();
    ASSERT_TRUE(claimed);
    EXPECT_EQ(claimed->attempts, 1) << "cycle " << cycle;
    ASSERT_EQ(s.runs().cancel(id).status, Transition::Ok);
    auto again = s.runs().submit(spec(1), 0);
    EXPECT_EQ(again.kind, SubmitKind::Requeued);
    EXPECT_EQ(again.run.attempts, 0) << "cycle " << cycle;
  }
  ASSERT_TRUE(s.runs().claim_next());
  ASSERT_TRUE(s.runs().fail(id, "engine failed", 1, 1));
  EXPECT_EQ(s.runs().retry(id).run->attempts, 0);
  ASSERT_TRUE(s.runs().claim_next());
  EXPECT_TRUE(s.runs().unclaim(id));  // a claim that never started does not count
  EXPECT_EQ(s.runs().get_run(id)->state, RunState::Queued);
  EXPECT_EQ(s.runs().get_run(id)->attempts, 0);
  EXPECT_EQ(s.runs().claim_next()->attempts, 1);
  EXPECT_TRUE(s.runs().requeue(id));  // interrupted by a shutdown: it ran, the attempt counts
  EXPECT_EQ(s.runs().get_run(id)->attempts, 1);
}

// The disk under the store fills up: on a tmpfs filled to the last byte, or (without permission to mount)
// with the store capped by PRAGMA max_page_count. Writes throw StoreError::Kind::Full and change nothing,
// reads work, and once there is space again the same writes succeed.
TEST(StoreFaults, FullDiskFailsWritesWithATypedErrorAndChangesNothing) {
  TempDir dir;
  TinyDisk disk(dir.path() / "disk", 4u << 20);
  const bool tmpfs = disk.mounted();
  RecordProperty("disk", tmpfs ? "tmpfs" : "max_page_count");
  std::cout << "[ disk     ] " << (tmpfs ? "a full tmpfs" : "PRAGMA max_page_count (" + disk.why_not() + ")") << "\n";
  const std::string path = tmpfs ? disk.file("s.db") : dir.file("s.db");
  std::optional<Store> s(std::in_place, path);
  const std::string done_id = s->runs().submit(spec(1), 0).run.id;
  ASSERT_TRUE(s->runs().claim_next());
  ASSERT_TRUE(s->runs().complete(done_id, big_completion(1)));
  const std::string running_id = s->runs().submit(spec(2), 0).run.id;
  const std::string queued_id = s->runs().submit(spec(3), 0).run.id;
  ASSERT_EQ(s->runs().claim_next()->id, running_id);
  const std::string result_before = s->blobs().result(done_id)->data;
  const auto runs_before = s->runs().list_runs({}, 0, 100);
  if (tmpfs) {
    ASSERT_GT(disk.fill(), 0u);
  } else {
    s.reset();  // checkpointed on close: the file holds every page
    StoreOptions o;
    o.max_pages = sql_scalar(path, "PRAGMA page_count");
    s.emplace(path, o);
  }

  EXPECT_EQ(thrown_kind([&] { s->runs().complete(running_id, big_completion(2)); }), StoreError::Kind::Full);
  SweepRequest sweep;
  for (int seed = 10; seed < 400; ++seed) sweep.specs.push_back(spec(seed));
  sweep.request = {{"seeds", 390}};
  sweep.request_hash = std::string(16, '0');
  EXPECT_EQ(thrown_kind([&] { s->sweeps().create_sweep(sweep); }), StoreError::Kind::Full);
  if (tmpfs) {  // on a full disk even the smallest write fails (a capped file still has room in its pages)
    EXPECT_EQ(thrown_kind([&] { s->runs().submit(spec(4), 0); }), StoreError::Kind::Full);
    EXPECT_EQ(thrown_kind([&] { s->runs().cancel(queued_id); }), StoreError::Kind::Full);
    EXPECT_EQ(thrown_kind([&] { s->check_writable(); }), StoreError::Kind::Full);
  }
  const FaultEpisode w = s->write_state();
  EXPECT_TRUE(w.failing);
  EXPECT_EQ(w.reason, "disk full");
  EXPECT_GE(w.failures, 2u);

  // Reads work; nothing changed.
  EXPECT_EQ(s->runs().get_run(running_id)->state, RunState::Running);
  EXPECT_FALSE(s->blobs().result(running_id));
  EXPECT_EQ(s->blobs().result(done_id)->data, result_before);
  const auto runs_after = s->runs().list_runs({}, 0, 100);
  ASSERT_EQ(runs_after.size(), runs_before.size());
  for (std::size_t i = 0; i < runs_before.size(); ++i) {
    EXPECT_EQ(runs_after[i].id, runs_before[i].id);
    EXPECT_EQ(runs_after[i].state, runs_before[i].state) << runs_before[i].id;
    EXPECT_EQ(runs_after[i].attempts, runs_before[i].attempts) << runs_before[i].id;
    EXPECT_EQ(runs_after[i].finished_at, runs_before[i].finished_at) << runs_before[i].id;
  }
  EXPECT_EQ(s->sweeps().list_sweeps(0, 10).size(), 0u);

  if (tmpfs) {
    disk.free_space();
  } else {
    s.reset();
    s.emplace(path);
  }
  EXPECT_TRUE(s->runs().complete(running_id, big_completion(2)));
  EXPECT_FALSE(s->write_state().failing);
  EXPECT_EQ(s->runs().get_run(running_id)->state, RunState::Done);
  EXPECT_EQ(s->sweeps().create_sweep(sweep).status, SweepStatus::Created);
  EXPECT_EQ(s->blobs().result(done_id)->data, result_before);
}

// A store written by the wgserverd of schema version 1 (tests/server/data/store-schema-v1.sql) opened by this
// one: migrated to the current schema in place, every run, result, digest and sweep kept, its runs shear
// runs; the daemon then computes its queued run and serves the old runs like new ones.
TEST(StoreMigration, SchemaVersionOneStoreKeepsItsRunsAsShearRuns) {
  TempDir dir;
  const std::string path = dir.file("old.db");
  {
    std::ifstream in(std::string(WG_SERVER_TEST_DATA) + "/store-schema-v1.sql");
    ASSERT_TRUE(in);
    const std::string sql((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    exec_sql(path, sql.c_str());
  }
  ASSERT_EQ(sql_scalar(path, "PRAGMA user_version"), 1);
  const std::map<std::string, RunState> runs_before = {{"f8bcc0d9ac58b427", RunState::Done},
                                                       {"d2b7d864245394f0", RunState::Done},
                                                       {"4b1e62c9479d98dd", RunState::Done},
                                                       {"d80bdfcb672345d5", RunState::Queued},
                                                       {"58a61a3ebabeeff8", RunState::Cancelled}};
  {
    Store s(path);
    EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
    const auto rows = s.runs().list_runs({}, 0, 100);
    ASSERT_EQ(rows.size(), runs_before.size());
    for (const auto& r : rows) {
      ASSERT_TRUE(runs_before.count(r.id)) << r.id;
      EXPECT_EQ(r.state, runs_before.at(r.id)) << r.id;
      EXPECT_EQ(r.protocol, wetgran::Protocol::Shear) << r.id;
      EXPECT_EQ(r.params["protocol"], "shear") << r.id;
    }
    RunFilter shear, cosine;
    shear.protocol = wetgran::Protocol::Shear;
    cosine.protocol = wetgran::Protocol::Cosine;
    EXPECT_EQ(s.runs().list_runs(shear, 0, 100).size(), runs_before.size());
    EXPECT_TRUE(s.runs().list_runs(cosine, 0, 100).empty());
    ASSERT_TRUE(s.blobs().result("f8bcc0d9ac58b427"));
    EXPECT_EQ(nlohmann::json::parse(blob_text(*s.blobs().result("f8bcc0d9ac58b427")))["status"], "ok");
    EXPECT_EQ(s.digest_rows().digests(digest_variant(true, false), 0.05, 6.0, std::nullopt).size(), 3u);
    const auto sweep = s.sweeps().get_sweep("s1");
    ASSERT_TRUE(sweep);
    EXPECT_EQ(sweep->total, 2);
    EXPECT_EQ(sweep->counts.at("done"), 2);
    EXPECT_EQ(s.runs().get_run("d2b7d864245394f0")->sweeps, std::vector<std::string>{"s1"});
    EXPECT_TRUE(s.digest_rows().cosine_digests({}, {}, {}).empty());
    // New runs of either protocol join the old ones.
    EXPECT_EQ(s.runs().submit(wetgran::run_spec_from_json(tiny_cosine_run()), 0).run.protocol, wetgran::Protocol::Cosine);
    EXPECT_EQ(s.runs().list_runs(cosine, 0, 100).size(), 1u);
  }
  EXPECT_EQ(sql_scalar(path, "SELECT value FROM meta WHERE key = 'schema_version'"), Store::kSchemaVersion);

  Daemon d(dir, {}, "old.db");
  d.start();
  auto c = d.client();
  const auto queued = wait_state(c, "d80bdfcb672345d5", {"done", "failed"});
  ASSERT_EQ(queued["state"], "done") << queued.dump() << "\n" << d.log();
  const auto listed = c.get("/v1/runs?protocol=shear").json()["runs"];
  EXPECT_EQ(listed.size(), runs_before.size());
  for (const auto& r : listed) EXPECT_EQ(r["protocol"], "shear") << r.dump();
  auto fit = c.get("/v1/fits?phi=0.7&eps=0.05&L=6");
  ASSERT_EQ(fit.status, 200) << fit.body;
  EXPECT_EQ(fit.json()["runs_done"], 4);  // three old runs and the one just computed; the cosine run is not one
  EXPECT_EQ(c.get("/v1/runs/f8bcc0d9ac58b427/result").json()["status"], "ok");
  EXPECT_EQ(d.terminate(), 0);
}

namespace {

// The store's schema objects, "type name: sql" in name order, but for SQLite's statistics (PRAGMA optimize).
std::vector<std::string> schema_objects(const std::string& db) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, "SELECT type, name, sql FROM sqlite_schema WHERE name NOT LIKE 'sqlite_stat%' ORDER BY name", -1, &st, nullptr),
            SQLITE_OK);
  std::vector<std::string> out;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const auto text = [&](int i) {
      const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st, i));
      return std::string(p ? p : "");
    };
    out.push_back(text(0) + " " + text(1) + ": " + text(2));
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

void load_dump(const std::string& db, const char* name) {
  std::ifstream in(std::string(WG_SERVER_TEST_DATA) + "/" + name);
  ASSERT_TRUE(in) << name;
  const std::string sql((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  exec_sql(db, sql.c_str());
}

// The StoreError a call throws, or a failure naming the call when it throws none.
template <class F>
std::string store_error_text(F&& f) {
  try {
    f();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::Corrupt) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no StoreError";
  return {};
}

bool has_part(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(StoreMigration, StoreOfTheCurrentSchemaOpensUnchangedAndWorks) {
  TempDir dir;
  const std::string old_path = dir.file("v5.db"), fresh_path = dir.file("fresh.db");
  load_dump(old_path, "store-schema-v5.sql");
  ASSERT_EQ(sql_scalar(old_path, "PRAGMA user_version"), Store::kSchemaVersion);
  { Store fresh(fresh_path); }
  // The schema this wgserverd creates (its CHECK constraints built from the names tables) is the stored one,
  // object by object.
  const auto stored = schema_objects(old_path);
  EXPECT_EQ(schema_objects(fresh_path), stored);

  Store s(old_path);
  EXPECT_EQ(s.schema_version(), Store::kSchemaVersion);
  const auto counts = s.runs().state_counts();
  EXPECT_EQ(counts.at("done"), 3);
  EXPECT_EQ(counts.at("queued"), 1);
  EXPECT_EQ(counts.at("cancelled"), 1);
  EXPECT_EQ(counts.at("running"), 0);
  const auto study = s.studies().get_study("st1");
  ASSERT_TRUE(study);
  EXPECT_EQ(study->state, StudyState::Met);
  EXPECT_EQ(s.studies().study_runs("st1").size(), 2u);
  EXPECT_FALSE(s.studies().update_study("st1", StudyState::Cancelled, "too late", {}));  // it has ended
  EXPECT_TRUE(s.studies().running_studies().empty());
  // The queue works on the old rows: the queued run is claimed, completed; the cancelled one retried.
  const auto claimed = s.runs().claim_next();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, "d80bdfcb672345d5");
  Completion c;
  c.result = Blob{"identity", "{\"status\":\"ok\"}"};
  EXPECT_TRUE(s.runs().complete(claimed->id, c));
  EXPECT_EQ(s.runs().get_run(claimed->id)->state, RunState::Done);
  EXPECT_EQ(s.runs().retry("58a61a3ebabeeff8").status, Transition::Ok);
  EXPECT_EQ(s.runs().get_run("58a61a3ebabeeff8")->state, RunState::Queued);
  RunFilter done;
  done.state = RunState::Done;
  EXPECT_EQ(s.runs().list_runs(done, 0, 100).size(), 4u);
  const auto created = s.studies().create_study(nlohmann::json::object(), nlohmann::json::object(), {spec(7)}, 0);
  EXPECT_EQ(created.first.state, StudyState::Running);
  EXPECT_EQ(s.studies().running_studies(), std::vector<std::string>{created.first.id});
  EXPECT_EQ(schema_objects(old_path), stored);  // opening and using it changed no schema object
}

TEST(Store, StoredRowWithAnUnknownNameIsAnErrorNamingTheRowAndTheName) {
  TempDir dir;
  const std::string path = dir.file("s.db");
  std::string id;
  {
    Store s(path);
    s.runs().submit(spec(1), 0);
    id = s.runs().submit(spec(2), 0).run.id;
    s.studies().create_study(nlohmann::json::object(), nlohmann::json::object(), {}, 0);
  }
  // Written past the CHECK constraints, as a damaged or foreign writer could.
  exec_sql(path,
           "PRAGMA ignore_check_constraints = ON; UPDATE runs SET state = 'paused' WHERE seq = 2; "
           "UPDATE studies SET state = 'sleeping'");
  Store s(path);
  const std::string run_error = store_error_text([&] { s.runs().get_run(id); });
  EXPECT_TRUE(has_part(run_error, "runs seq 2")) << run_error;
  EXPECT_TRUE(has_part(run_error, "unknown run state 'paused'")) << run_error;
  EXPECT_TRUE(has_part(run_error, "queued, running, done, failed, cancelled")) << run_error;
  store_error_text([&] { s.runs().list_runs({}, 0, 100); });  // not read as failed, nor skipped
  const std::string count_error = store_error_text([&] { s.runs().state_counts(); });
  EXPECT_TRUE(has_part(count_error, "1 with unknown run state 'paused'")) << count_error;
  const std::string study_error = store_error_text([&] { s.studies().get_study("st1"); });
  EXPECT_TRUE(has_part(study_error, "studies seq 1")) << study_error;
  EXPECT_TRUE(has_part(study_error, "unknown study state 'sleeping'")) << study_error;
  // The protocol column, which has no CHECK constraint, is read the same way.
  exec_sql(path, "UPDATE runs SET state = 'queued', protocol = 'vortex' WHERE seq = 2");
  const std::string protocol_error = store_error_text([&] { s.runs().get_run(id); });
  EXPECT_TRUE(has_part(protocol_error, "runs seq 2")) << protocol_error;
  EXPECT_TRUE(has_part(protocol_error, "unknown protocol 'vortex'")) << protocol_error;
}

// The store's SQL takes run states, study states and protocols as bound parameters (and its CHECK constraints
// from the names tables): no source file of the store spells one of those names as an SQL literal.
TEST(Store, ItsSqlSpellsNoStateOrProtocolNameAsALiteral) {
  std::vector<std::string> names;
  for (const auto& e : wetgran::kRunStateNames.entries()) names.emplace_back(e.name);
  for (const auto& e : wetgran::kStudyStateNames.entries()) names.emplace_back(e.name);
  for (const auto& e : wetgran::kProtocolNames.entries()) names.emplace_back(e.name);
  ASSERT_GE(names.size(), 10u);
  int files = 0;
  // server/src/store of the source tree, from this test's data folder (tests/server/data).
  const auto store_sources = std::filesystem::path(WG_SERVER_TEST_DATA) / ".." / ".." / ".." / "server" / "src" / "store";
  for (const auto& entry : std::filesystem::directory_iterator(store_sources)) {
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++files;
    for (const auto& name : names)
      EXPECT_EQ(text.find("'" + name + "'"), std::string::npos)
          << entry.path() << " spells '" << name << "': bind to_string(...) of the enum instead";
  }
  EXPECT_GE(files, 10);
}
