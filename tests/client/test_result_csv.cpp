// A run's result as CSV (result_csv.h, csv.h), read back by an RFC 4180 reader.
#include <gtest/gtest.h>

#include <sstream>

#include "cli_harness.h"
#include "csv.h"
#include "result_csv.h"

using namespace wgclient;

namespace {

nlohmann::json snapshot(double strain, bool window) {
  nlohmann::json s = {{"strain", strain},
                      {"time", strain * 10},
                      {"stress",
                       {{"xx", 0.1}, {"xy", 0.2}, {"yx", 0.2}, {"yy", 0.3},
                        {"kinetic", {{"xx", 0.01}, {"xy", 0.02}, {"yx", 0.02}, {"yy", 0.03}}},
                        {"contact", {{"xx", 0.09}, {"xy", 0.18}, {"yx", 0.18}, {"yy", 0.27}}}}},
                      {"stripes", {{"v_y", {-0.9, -0.7, -0.5, -0.3, -0.1, 0.1, 0.3, 0.5, 0.7, 0.9}}, {"density", {1, 1}}}},
                      {"bridges", 87},
                      {"ruptures", 5},
                      {"energy", {{"kinetic", 0.4}, {"elastic", 0.2}, {"capillary", -0.1}, {"total", 0.5},
                                  {"work_shear", 0.6}, {"dissipated", 0.25}, {"residual", 1e-5}}}};
  if (window) s["window"] = {{"stress", {{"xx", 1}, {"xy", 2}, {"yx", 2}, {"yy", 3}}}, {"v_y", std::vector<double>(10, 0.5)}, {"steps", 100}};
  return s;
}

}  // namespace

TEST(Csv, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_field("abc"), "abc");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  std::ostringstream out;
  write_csv_row(out, {"a,b", "c\"d", "", "e\nf"});
  const auto rows = wgtest::parse_csv(out.str());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a,b", "c\"d", "", "e\nf"}));
}

TEST(ResultCsv, OneRowPerSnapshotWithTheDocumentedColumns) {
  nlohmann::json result = {{"status", "ok"}, {"snapshots", {snapshot(4.0, true), snapshot(4.1, true)}}};
  std::ostringstream out;
  EXPECT_EQ(write_result_csv(out, result), 2u);
  const auto rows = wgtest::parse_csv(out.str());
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  const std::vector<std::string> first = {"strain", "time", "stress_xx", "stress_xy", "stress_yx", "stress_yy"};
  EXPECT_EQ(std::vector<std::string>(h.begin(), h.begin() + 6), first);
  auto col = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return static_cast<std::size_t>(it - h.begin());
  };
  for (const auto& r : rows) EXPECT_EQ(r.size(), h.size());
  EXPECT_EQ(std::stod(rows[2][col("strain")]), 4.1);
  EXPECT_EQ(rows[1][col("bridges")], "87");
  EXPECT_EQ(rows[1][col("ruptures")], "5");
  EXPECT_EQ(std::stod(rows[1][col("energy_residual")]), 1e-5);
  EXPECT_EQ(std::stod(rows[1][col("kinetic_yy")]), 0.03);
  EXPECT_EQ(std::stod(rows[1][col("contact_xy")]), 0.18);
  EXPECT_EQ(std::stod(rows[1][col("v_y_0")]), -0.9);
  EXPECT_EQ(std::stod(rows[1][col("v_y_9")]), 0.9);
  EXPECT_EQ(std::stod(rows[1][col("window_xy")]), 2.0);
  EXPECT_EQ(rows[1][col("window_steps")], "100");
  EXPECT_EQ(std::find(h.begin(), h.end(), "accepted"), h.end());  // not in the result: no column
}

TEST(ResultCsv, WithoutProfilesOrWindowsThoseColumnsAreLeftOut) {
  auto s = snapshot(4.0, false);
  s.erase("stripes");
  s["accepted"] = true;
  std::ostringstream out;
  write_result_csv(out, {{"snapshots", {s}}});
  const auto rows = wgtest::parse_csv(out.str());
  ASSERT_EQ(rows.size(), 2u);
  const auto& h = rows[0];
  EXPECT_EQ(std::find(h.begin(), h.end(), "v_y_0"), h.end());
  EXPECT_EQ(std::find(h.begin(), h.end(), "window_xx"), h.end());
  EXPECT_EQ(h[2], "accepted");
  EXPECT_EQ(rows[1][2], "true");
}

TEST(ResultCsv, NoSnapshotsGivesTheHeaderOnly) {
  std::ostringstream out;
  EXPECT_EQ(write_result_csv(out, {{"status", "failed"}, {"snapshots", nlohmann::json::array()}}), 0u);
  EXPECT_EQ(wgtest::parse_csv(out.str()).size(), 1u);
}
