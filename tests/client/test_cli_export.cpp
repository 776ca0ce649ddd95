// wgclient export against a real daemon: what it writes (stdout or -o FILE) is byte for byte what GET /v1/export
// answers for the same query, in both formats and layouts; the daemon's problems and bad options exit as the
// other commands do.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "cli_harness.h"
#include "http_client.h"
#include "server_url.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;

namespace {

const std::vector<std::string> kGrid = {"--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1:0.2:0.1", "--L", "8",
                                        "--seeds", "2", "--strain", "1", "--strain-skip", "0.5", "--snapshots", "4"};

class CliExport : public ::testing::Test {
 protected:
  wgtest::TempDir dir;
  std::unique_ptr<wgtest::Daemon> daemon;
  void SetUp() override {
    daemon = std::make_unique<wgtest::Daemon>(dir);
    const auto r = cli(cat({"sweep", "--wait"}, kGrid));
    ASSERT_EQ(r.code, 0) << r.all();
  }
  wgtest::CliResult cli(const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon->url()}, args)); }
  // The daemon's answer to GET target, read whole.
  std::string api_bytes(const std::string& target) {
    wgclient::HttpClient http(wgclient::parse_server_url(daemon->url()), std::nullopt);
    const auto r = http.request("GET", target);
    EXPECT_EQ(r.status, 200) << r.body;
    return r.body;
  }
};

}  // namespace

TEST_F(CliExport, WritesTheApisBytes) {
  // The client sends every analysis option (given or the default), which the daemon reads as their absence.
  const std::string options = "&filter=amplitude&threshold=0.6&window=false&bootstrap=200&skip_sparse=false";
  auto r = cli({"export", "--sweep", "s1", "--threshold", "0.6"});
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string csv = api_bytes("/v1/export?sweep=s1&threshold=0.6");
  EXPECT_EQ(r.out, csv);
  EXPECT_EQ(r.out, api_bytes("/v1/export?sweep=s1" + options));
  const auto rows = wgtest::parse_csv(r.out);
  EXPECT_EQ(rows.size(), 1u + 4 * 4);

  r = cli({"export", "--sweep", "s1", "--per", "run", "--format", "jsonl"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.out, api_bytes("/v1/export?sweep=s1&per=run&format=jsonl"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);

  r = cli({"export", "--eps", "0.05", "--shear-rate", "0.2", "--filter", "local", "--window"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.out, api_bytes("/v1/export?eps=0.05&shear_rate=0.2&filter=local&window=true"));
  EXPECT_EQ(wgtest::parse_csv(r.out).size(), 1u + 2 * 4);

  const std::string file = dir.file("sweep.jsonl");
  r = cli({"--json", "export", "--sweep", "s1", "-o", file});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.out, "");
  std::ifstream in(file, std::ios::binary);
  std::stringstream written;
  written << in.rdbuf();
  EXPECT_EQ(written.str(), api_bytes("/v1/export?sweep=s1&format=jsonl"));
}

TEST_F(CliExport, ProblemsAndBadOptions) {
  auto r = cli({"export", "--sweep", "s9"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "no sweep with id 's9'")) << r.all();
  EXPECT_EQ(r.out, "");
  r = cli({"export", "--state", "failed"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "state")) << r.all();
  r = cli({"export", "--threshold", "-1"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--threshold")) << r.all();
  r = cli({"export", "--per", "rows"});
  EXPECT_EQ(r.code, 2) << r.all();
  r = cli({"--json", "export", "--format", "csv"});
  EXPECT_EQ(r.code, 2) << r.all();
}

TEST_F(CliExport, NoRowsExitsFourAndTheFileGetsItsMetadata) {
  auto r = cli({"export", "--phi", "0.9"});
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "no rows")) << r.all();
  EXPECT_EQ(wgtest::parse_csv(r.out).size(), 1u) << "the header alone";

  const std::string file = dir.file("sweep.csv");
  r = cli({"export", "--sweep", "s1", "--threshold", "0.6", "--window", "-o", file});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.err, "16 rows")) << r.err;
  std::ifstream in(file + ".meta.json");
  ASSERT_TRUE(in) << "no sidecar";
  const auto meta = nlohmann::json::parse(in);
  EXPECT_EQ(meta["kind"], "export_metadata");
  EXPECT_EQ(meta["selection"]["sweep"], "s1");
  EXPECT_EQ(meta["acceptance"]["threshold"], 0.6);
  EXPECT_EQ(meta["acceptance"]["window"], true);
  std::ifstream csv(file);
  std::stringstream text;
  text << csv.rdbuf();
  const auto header = wgtest::parse_csv(text.str()).at(0);
  ASSERT_EQ(meta["columns"].size(), header.size());
  for (std::size_t i = 0; i < header.size(); ++i) EXPECT_EQ(meta["columns"][i]["name"], header[i]);
}

TEST_F(CliExport, FetchCsvIsTheRunsRowsOfTheExportWithProfiles) {
  auto r = cli({"--json", "export", "--sweep", "s1", "--per", "run"});
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string id = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')))["run_id"];
  const auto fetched = cli({"fetch", id, "--format", "csv"});
  ASSERT_EQ(fetched.code, 0) << fetched.all();
  const auto exported = cli({"export", "--sweep", "s1", "--stripe-profiles"});
  ASSERT_EQ(exported.code, 0) << exported.all();
  const auto rows = wgtest::parse_csv(exported.out), mine = wgtest::parse_csv(fetched.out);
  ASSERT_EQ(mine.size(), 1u + 4);
  EXPECT_EQ(mine[0], rows[0]) << "one column layout";
  EXPECT_NE(std::find(mine[0].begin(), mine[0].end(), "window_v_y_9"), mine[0].end());
  std::size_t same = 0;
  for (const auto& row : rows)
    for (std::size_t i = 1; i < mine.size(); ++i) same += row == mine[i];
  EXPECT_EQ(same, 4u) << "the run's rows of the export";
}
