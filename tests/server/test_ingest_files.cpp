// Ingest from the worker's stored form of its result (wetgran/run/stored_result.h): the store keeps the bytes the
// worker wrote, and a result.json without a usable stored form fails its run with a reason that names the file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.h"
#include "wetgran/run/stored_result.h"
#include "wetgran/support/gzip.h"

using namespace wgtest;
namespace fs = std::filesystem;

namespace {

fs::path built_wgsim() { return fs::path(WGSERVERD_PATH).parent_path() / ".." / "common" / "wgsim"; }

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A worker program that runs the real wgsim in the run's directory and then runs `after` (a shell command) there.
fs::path worker_then(const fs::path& dir, const std::string& after) {
  const fs::path script = dir / "wgsim-then";
  std::ofstream(script) << "#!/bin/sh\n'" << fs::canonical(built_wgsim()).string() << "' \"$@\"\nrc=$?\n"
                        << after << "\nexit $rc\n";
  ::chmod(script.c_str(), 0755);
  return script;
}

}  // namespace

TEST(IngestFiles, TheStoreKeepsTheBytesTheWorkerWrote) {
  TempDir dir;
  const fs::path kept = dir.path() / "kept";
  fs::create_directories(kept);
  Daemon d(dir, {"--workers", "1", "--wgsim", worker_then(dir.path(), "cp * '" + kept.string() + "'/").string()});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", tiny_run(7));
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  ASSERT_EQ(wait_state(c, id, {"done", "failed"})["state"], "done");

  auto gz = c.request("GET", "/v1/runs/" + id + "/result", {}, {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(gz.status, 200);
  EXPECT_EQ(gz.header("content-encoding"), "gzip");
  EXPECT_TRUE(gz.body == file_text(kept / wetgran::kStoredResultFile)) << "the stored result is the worker's bytes";
  auto frame = c.request("GET", "/v1/runs/" + id + "/frame", {}, {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(frame.status, 200);
  EXPECT_TRUE(frame.body == file_text(kept / wetgran::kStoredFrameFile));

  // What the worker stored is result.json as it reads, split into the result and its frame.
  auto full = nlohmann::json::parse(file_text(kept / wetgran::kResultFile));
  const auto frame_json = full.at("frame");
  full.erase("frame");
  EXPECT_EQ(wetgran::gzip_decompress(gz.body), full.dump());
  EXPECT_EQ(wetgran::gzip_decompress(frame.body), frame_json.dump());
  EXPECT_EQ(d.terminate(), 0);
}

TEST(IngestFiles, ADoneResultWithoutItsStoredFormFailsItsRunNamingTheFile) {
  struct Damage {
    std::string command, named;
  };
  for (const Damage& damage : {Damage{"rm -f result.stored.gz", "result.stored.gz: missing"},
                               Damage{"rm -f result.summary.json", "result.summary.json: missing"},
                               Damage{"echo ' ' >> result.json", "result.summary.json: of another result.json"},
                               Damage{"echo x >> frame.stored.gz", "frame.stored.gz: "}}) {
    TempDir dir;
    Daemon d(dir, {"--workers", "1", "--wgsim", worker_then(dir.path(), damage.command).string()});
    d.start();
    auto c = d.client();
    auto r = c.post_json("/v1/runs", tiny_run(8));
    ASSERT_EQ(r.status, 202) << r.body;
    const auto rec = wait_state(c, r.json()["id"], {"done", "failed"});
    EXPECT_EQ(rec["state"], "failed") << damage.command;
    const std::string error = rec.value("error", std::string());
    EXPECT_NE(error.find("the worker's result cannot be used"), std::string::npos) << error;
    EXPECT_NE(error.find(damage.named), std::string::npos) << damage.command << ": " << error;
    EXPECT_EQ(d.terminate(), 0);
  }
}
