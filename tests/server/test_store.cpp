// The store on its own, and the daemon's refusal of stores it cannot use.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <fstream>

#include "daemon.h"
#include "ingest.h"
#include "store.h"
#include "test_support.h"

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

}  // namespace

TEST(Store, QueueOrderIsPriorityThenFifo) {
  TempDir dir;
  Store s(dir.file("s.db"));
  s.submit(spec(1), 0);
  s.submit(spec(2), 5);
  s.submit(spec(3), 0);
  s.submit(spec(4), 5);
  std::vector<std::uint64_t> order;
  while (auto r = s.claim_next()) order.push_back(r->params["seed"].get<std::uint64_t>());
  EXPECT_EQ(order, (std::vector<std::uint64_t>{2, 4, 1, 3}));
}

TEST(Store, ResultIsWrittenWithTheStateChangeOnly) {
  TempDir dir;
  Store s(dir.file("s.db"));
  auto a = s.submit(spec(1), 0).run;
  Completion c;
  c.result = Blob{"identity", "{\"status\":\"ok\"}"};
  EXPECT_FALSE(s.complete(a.id, c));  // not running: refused, nothing written
  EXPECT_FALSE(s.result(a.id));
  ASSERT_TRUE(s.claim_next());
  EXPECT_TRUE(s.cancel(a.id).status == Transition::Ok);
  EXPECT_FALSE(s.complete(a.id, c));  // cancelled meanwhile: the late result is discarded
  EXPECT_FALSE(s.result(a.id));
  EXPECT_EQ(s.submit(spec(1), 0).kind, SubmitKind::Requeued);
  ASSERT_TRUE(s.claim_next());
  EXPECT_TRUE(s.complete(a.id, c));
  ASSERT_TRUE(s.result(a.id));
  EXPECT_EQ(blob_text(*s.result(a.id)), "{\"status\":\"ok\"}");
  EXPECT_EQ(s.get_run(a.id)->state, RunState::Done);
  EXPECT_EQ(s.submit(spec(1), 0).kind, SubmitKind::Existing);
}

TEST(Store, RecoverInterruptedRequeuesThenFailsAfterMaxAttempts) {
  TempDir dir;
  StoreOptions o;
  o.max_attempts = 2;
  const std::string path = dir.file("s.db");
  std::string id;
  {
    Store s(path, o);
    id = s.submit(spec(1), 0).run.id;
    s.claim_next();
  }
  {
    Store s(path, o);
    EXPECT_EQ(s.recover_interrupted(), std::make_pair(1, 0));
    EXPECT_EQ(s.get_run(id)->state, RunState::Queued);
    s.claim_next();  // attempt 2, interrupted again
  }
  Store s(path, o);
  EXPECT_EQ(s.recover_interrupted(), std::make_pair(0, 1));
  EXPECT_EQ(s.get_run(id)->state, RunState::Failed);
  EXPECT_NE(s.get_run(id)->error.find("interrupted"), std::string::npos);
  EXPECT_EQ(s.retry(id).status, Transition::Ok);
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
    EXPECT_EQ(d.run_to_exit(), kExitStore);
    EXPECT_NE(d.log().find("not an SQLite database"), std::string::npos) << d.log();
  }
  {  // SQLite, but someone else's
    exec_sql(dir.file("other.db"), "CREATE TABLE customers (id INTEGER PRIMARY KEY, name TEXT)");
    Daemon d(dir, {}, "other.db");
    EXPECT_EQ(d.run_to_exit(), kExitStore);
    EXPECT_NE(d.log().find("not a wetgran store"), std::string::npos) << d.log();
  }
  {  // ours, from a newer wgserverd
    { Store s(dir.file("new.db")); }
    exec_sql(dir.file("new.db"), "PRAGMA user_version = 99");
    Daemon d(dir, {}, "new.db");
    EXPECT_EQ(d.run_to_exit(), kExitStore);
    EXPECT_NE(d.log().find("newer"), std::string::npos) << d.log();
  }
  {  // a directory where the file should be
    std::filesystem::create_directory(dir.file("dir.db"));
    Daemon d(dir, {}, "dir.db");
    EXPECT_EQ(d.run_to_exit(), kExitStore);
  }
  {  // in use by another daemon
    Daemon a(dir, {"--workers", "0"}, "busy.db");
    a.start();
    Daemon b(dir, {"--workers", "0"}, "busy.db");
    EXPECT_EQ(b.run_to_exit(), kExitStore);
    EXPECT_NE(b.log().find("in use"), std::string::npos) << b.log();
  }
}
