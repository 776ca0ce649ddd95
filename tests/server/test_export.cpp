// GET /v1/export through a real daemon: the rows of a small sweep (one per snapshot of its done runs, or one
// per run), the header once, the accepted flags and deviations of GET /v1/runs/{id}/acceptance, JSON lines
// with the CSV's columns and numbers, the run filters, and problems naming the field.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

using namespace wgtest;

namespace {

// A threshold at which the tiny runs have both accepted and rejected snapshots.
constexpr const char* kThreshold = "threshold=0.6";
constexpr int kSnapshots = 4;

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + sep.size();
  }
}

// A CSV body (no quoted cells in these tables): rows of cells, the header first.
std::vector<std::vector<std::string>> csv_rows(const std::string& body) {
  EXPECT_TRUE(body.size() >= 2 && body.substr(body.size() - 2) == "\r\n") << "every line ends in CRLF";
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : split(body.substr(0, body.size() - 2), "\r\n")) rows.push_back(split(line, ","));
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// A daemon with a finished 2-rate x 2-seed sweep "s1" of tiny shear runs, one more shear run outside it and a
// cosine run.
class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    d.start();
    c = d.client();
    nlohmann::json grid = tiny_run();
    grid.erase("seed");
    grid["shear_rate"] = {0.05, 0.1};
    grid["seeds"] = 2;
    grid["snapshots"] = kSnapshots;
    auto s = c.post_json("/v1/sweeps", grid);
    ASSERT_EQ(s.status, 202) << s.body;
    const auto sweep = s.json();
    for (const auto& r : sweep["runs"]) sweep_runs.insert(r["id"].get<std::string>());
    nlohmann::json extra = tiny_run(7);
    extra["snapshots"] = kSnapshots;
    auto e = c.post_json("/v1/runs", extra);
    ASSERT_EQ(e.status, 202) << e.body;
    extra_run = e.json()["id"];
    auto k = c.post_json("/v1/runs", tiny_cosine_run());
    ASSERT_EQ(k.status, 202) << k.body;
    cosine_run = k.json()["id"];
    for (const auto& id : sweep_runs) wait_state(c, id, {"done"});
    wait_state(c, extra_run, {"done"});
    wait_state(c, cosine_run, {"done"});
  }

  TempDir dir;
  Daemon d{dir};
  Client c{0};
  std::set<std::string> sweep_runs;
  std::string extra_run, cosine_run;
};

TEST_F(Export, SnapshotRowsOfASweepCarryTheAcceptanceVerdicts) {
  auto r = c.get(std::string("/v1/export?sweep=s1&") + kThreshold);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.header("transfer-encoding"), "chunked");
  EXPECT_EQ(r.header("content-type").rfind("text/csv", 0), 0u);
  const auto rows = csv_rows(r.body);
  ASSERT_EQ(rows.size(), 1 + sweep_runs.size() * kSnapshots);
  const auto& header = rows[0];
  EXPECT_EQ(std::set<std::string>(header.begin(), header.end()).size(), header.size()) << "unique column names";
  for (const char* name : {"run_id", "sweep_id", "phi", "eps", "shear_rate", "L", "seed", "strain", "snapshot",
                           "snapshot_strain", "stress_xy", "window_stress_xy", "energy_work_shear", "accepted",
                           "max_deviation"})
    EXPECT_NE(std::find(header.begin(), header.end(), name), header.end()) << name;
  const auto id = column(header, "run_id"), sweep = column(header, "sweep_id"), snap = column(header, "snapshot"),
             acc = column(header, "accepted"), dev = column(header, "max_deviation"),
             strain = column(header, "snapshot_strain"), rate = column(header, "shear_rate");
  std::map<std::string, std::vector<std::vector<std::string>>> by_run;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size()) << "row " << i;
    EXPECT_NE(rows[i], header) << "the header appears once";
    EXPECT_EQ(rows[i][sweep], "s1");
    by_run[rows[i][id]].push_back(rows[i]);
  }
  std::set<std::string> ids;
  for (const auto& [run, _] : by_run) ids.insert(run);
  EXPECT_EQ(ids, sweep_runs);
  int accepted = 0, rejected = 0;
  for (const auto& [run, run_rows] : by_run) {
    auto a = c.get("/v1/runs/" + run + "/acceptance?" + kThreshold);
    ASSERT_EQ(a.status, 200) << a.body;
    const auto acceptance = a.json();
    const auto& verdicts = acceptance["snapshots"];
    ASSERT_EQ(run_rows.size(), verdicts.size());
    for (std::size_t i = 0; i < run_rows.size(); ++i) {
      const auto& v = verdicts[i];
      EXPECT_EQ(run_rows[i][snap], std::to_string(i));
      EXPECT_EQ(std::stod(run_rows[i][strain]), v["strain"].get<double>());
      EXPECT_EQ(std::stod(run_rows[i][rate]), acceptance["params"]["shear_rate"].get<double>());
      EXPECT_EQ(run_rows[i][acc], v["accepted"].get<bool>() ? "true" : "false") << run << " snapshot " << i;
      EXPECT_EQ(std::stod(run_rows[i][dev]), v["max_deviation"].get<double>()) << run << " snapshot " << i;
      ++(v["accepted"].get<bool>() ? accepted : rejected);
    }
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(rejected, 0);
}

TEST_F(Export, SnapshotValuesAreTheStoredResultsNumbers) {
  const std::string run = *sweep_runs.begin();
  auto r = c.get("/v1/export?sweep=s1&format=jsonl");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto result = c.get("/v1/runs/" + run + "/result").json();
  std::size_t seen = 0;
  for (const auto& line : split(r.body, "\n")) {
    if (line.empty()) continue;
    const auto row = nlohmann::json::parse(line);
    if (row["run_id"] != run) continue;
    const auto& s = result["snapshots"][row["snapshot"].get<std::size_t>()];
    EXPECT_EQ(row["stress_xy"], s["stress"]["xy"]);
    EXPECT_EQ(row["stress_contact_yy"], s["stress"]["contact"]["yy"]);
    EXPECT_EQ(row["stress_capillary_xy"], s["stress"]["capillary"]["xy"]);
    EXPECT_EQ(row["energy_residual"], s["energy"]["residual"]);
    EXPECT_EQ(row["bridges"], s["bridges"]);
    EXPECT_EQ(row["window_stress_xy"], s.contains("window") ? s["window"]["stress"]["xy"] : nlohmann::json());
    EXPECT_EQ(row["seed"], result["params"]["seed"]);
    EXPECT_EQ(row["dt"], result["params"]["dt"]);
    ++seen;
  }
  EXPECT_EQ(seen, static_cast<std::size_t>(kSnapshots));
}

TEST_F(Export, JsonLinesHaveTheColumnsAndNumbersOfTheCsv) {
  auto csv = c.get(std::string("/v1/export?sweep=s1&") + kThreshold);
  auto jsonl = c.get(std::string("/v1/export?sweep=s1&format=jsonl&") + kThreshold);
  ASSERT_EQ(jsonl.status, 200) << jsonl.body;
  EXPECT_EQ(jsonl.header("content-type"), "application/x-ndjson");
  const auto rows = csv_rows(csv.body);
  auto lines = split(jsonl.body, "\n");
  ASSERT_EQ(lines.back(), "");
  lines.pop_back();
  ASSERT_EQ(lines.size() + 1, rows.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto row = nlohmann::ordered_json::parse(lines[i]);  // each line is one JSON document
    std::vector<std::string> keys;
    for (const auto& [k, v] : row.items()) keys.push_back(k);
    ASSERT_EQ(keys, rows[0]) << "line " << i;
    std::size_t k = 0;
    for (const auto& [name, v] : row.items()) {
      const std::string& cell = rows[i + 1][k++];
      if (v.is_null()) EXPECT_EQ(cell, "") << name;
      else if (v.is_string()) EXPECT_EQ(cell, v.get<std::string>()) << name;
      else EXPECT_EQ(cell, v.dump()) << name;  // the same shortest round-trip text
    }
  }
}

TEST_F(Export, PerRunRowsHaveTheSummaryAndTheCounts) {
  auto r = c.get(std::string("/v1/export?sweep=s1&per=run&") + kThreshold);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto rows = csv_rows(r.body);
  ASSERT_EQ(rows.size(), 1 + sweep_runs.size());
  const auto& h = rows[0];
  EXPECT_EQ(std::find(h.begin(), h.end(), "snapshot"), h.end());
  const auto id = column(h, "run_id"), status = column(h, "status"), cpu = column(h, "cpu_seconds"),
             engine = column(h, "engine_version"), acc = column(h, "accepted"), rej = column(h, "rejected"),
             xy = column(h, "stress_mean_xy"), dt = column(h, "run_dt");
  std::set<std::string> ids;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ids.insert(row[id]);
    const auto result = c.get("/v1/runs/" + row[id] + "/result").json();
    const auto a = c.get("/v1/runs/" + row[id] + "/acceptance?" + kThreshold).json();
    EXPECT_EQ(row[status], "ok");
    EXPECT_EQ(row[engine], result["engine_version"].get<std::string>());
    EXPECT_EQ(std::stod(row[cpu]), result["cpu_seconds"].get<double>());
    EXPECT_EQ(std::stod(row[xy]), result["summary"]["stress_mean"]["xy"].get<double>());
    EXPECT_EQ(std::stod(row[dt]), result["dt"].get<double>());
    EXPECT_EQ(row[acc], a["accepted"].dump());
    EXPECT_EQ(row[rej], a["rejected"].dump());
  }
  EXPECT_EQ(ids, sweep_runs);
}

TEST_F(Export, RunFiltersSelectAndProtocolsAreExportedOneAtATime) {
  auto r = c.get("/v1/export?eps=0.05&L=8&protocol=shear&per=run");
  ASSERT_EQ(r.status, 200) << r.body;
  auto rows = csv_rows(r.body);
  ASSERT_EQ(rows.size(), 1 + sweep_runs.size() + 1);
  const auto id = column(rows[0], "run_id"), sweep = column(rows[0], "sweep_id");
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(rows[i][sweep], rows[i][id] == extra_run ? "" : "s1") << "the runs' own sweeps";
  r = c.get("/v1/export?shear_rate=0.1&per=run");  // shear_rate selects shear runs: no protocol needed
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(csv_rows(r.body).size(), 1u + 2 + 1);

  r = c.get("/v1/export?per=run");
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "protocol");

  r = c.get("/v1/export?protocol=cosine");
  ASSERT_EQ(r.status, 200) << r.body;
  rows = csv_rows(r.body);
  ASSERT_EQ(rows.size(), 1u + 2);  // the cosine run's 2 snapshots
  const auto& h = rows[0];
  for (const char* name : {"force_amplitude", "time", "snapshot_time", "force", "V", "energy_work_field"})
    EXPECT_NE(std::find(h.begin(), h.end(), name), h.end()) << name;
  for (const char* name : {"shear_rate", "accepted", "snapshot_strain", "energy_work_shear"})
    EXPECT_EQ(std::find(h.begin(), h.end(), name), h.end()) << name;
  EXPECT_EQ(rows[1][column(h, "run_id")], cosine_run);

  r = c.get("/v1/export?phi=0.5&protocol=shear");  // nothing selected: the header alone
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(csv_rows(r.body).size(), 1u);
}

TEST_F(Export, TheDataDictionaryIsTheExportsColumnsWithUnits) {
  for (const std::string layout : {"per=snapshot", "per=run", "per=snapshot&stripe_profiles=true"}) {
    const auto dict = c.get("/v1/export/columns?protocol=shear&" + layout);
    ASSERT_EQ(dict.status, 200) << dict.body;
    const auto r = c.get("/v1/export?sweep=s1&" + layout);
    ASSERT_EQ(r.status, 200) << r.body;
    const auto header = csv_rows(r.body).at(0);
    const auto dictionary = dict.json();
    const auto& columns = dictionary["columns"];
    ASSERT_EQ(columns.size(), header.size()) << layout;
    for (std::size_t i = 0; i < header.size(); ++i) {
      EXPECT_EQ(columns[i]["name"], header[i]) << layout;
      EXPECT_TRUE(columns[i]["unit"].is_string() && columns[i]["description"].is_string()) << columns[i].dump();
    }
    const auto meta = c.get("/v1/export?sweep=s1&format=json-meta&" + layout);
    ASSERT_EQ(meta.status, 200) << meta.body;
    EXPECT_EQ(meta.json()["columns"], columns) << layout;
  }
  const auto dict = c.get("/v1/export/columns").json().at("columns");
  const auto unit_of = [&](const std::string& name) {
    for (const auto& col : dict)
      if (col["name"] == name) return col["unit"].get<std::string>();
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_EQ(unit_of("stress_xy"), "F_c/D");
  EXPECT_EQ(unit_of("shear_rate"), "1/tau");
  EXPECT_EQ(unit_of("snapshot_time"), "tau");
  EXPECT_EQ(c.get("/v1/export/columns?protocol=cosine&per=run").status, 200);
  EXPECT_EQ(c.get("/v1/export/columns?per=rows").status, 422);
}

TEST_F(Export, ProfilesAreOptInAndAcceptedIsAlwaysABoolean) {
  auto r = c.get("/v1/export?run=" + extra_run + "&stripe_profiles=true&window=true&" + kThreshold);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto rows = csv_rows(r.body);
  ASSERT_EQ(rows.size(), 1u + kSnapshots);
  const auto& h = rows[0];
  const auto result = c.get("/v1/runs/" + extra_run + "/result").json();
  const auto v3 = column(h, "v_y_3"), w3 = column(h, "window_v_y_3"), judged = column(h, "judged"),
             acc = column(h, "accepted"), dev = column(h, "max_deviation");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& snapshot = result["snapshots"][i - 1];
    EXPECT_EQ(rows[i][column(h, "run_id")], extra_run);
    EXPECT_EQ(std::stod(rows[i][v3]), snapshot["stripes"]["v_y"][3].get<double>());
    EXPECT_TRUE(rows[i][acc] == "true" || rows[i][acc] == "false") << rows[i][acc];
    if (!snapshot.contains("window")) {  // the first snapshot: nothing to judge with window=true
      EXPECT_EQ(rows[i][w3], "");
      EXPECT_EQ(rows[i][judged], "false");
      EXPECT_EQ(rows[i][acc], "false");
      EXPECT_EQ(rows[i][dev], "");
    } else {
      EXPECT_EQ(std::stod(rows[i][w3]), snapshot["window"]["v_y"][3].get<double>());
      EXPECT_EQ(rows[i][judged], "true");
    }
  }
  EXPECT_EQ(result["snapshots"][0].contains("window"), false) << "the first snapshot has no window";
  EXPECT_EQ(c.get("/v1/export?sweep=s1").body.find("v_y_0"), std::string::npos) << "no profiles by default";
  EXPECT_EQ(c.get("/v1/export?sweep=s1&per=run&stripe_profiles=true").status, 422);
  EXPECT_EQ(c.get("/v1/export?run=0123456789abcdef").status, 404);
  const auto meta = c.get("/v1/export?run=" + extra_run + "&window=true&format=json-meta&" + kThreshold).json();
  EXPECT_EQ(meta["selection"]["run"], extra_run);
  EXPECT_EQ(meta["acceptance"]["window"], true);
  EXPECT_EQ(meta["acceptance"]["threshold"], 0.6);
}

TEST_F(Export, BadQueriesNameTheField) {
  struct Case {
    std::string query;
    int status;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"sweep=s1&per=rows", 422, "per"},         {"sweep=s1&format=xml", 422, "format"},
      {"sweep=s1&bogus=1", 400, "bogus"},        {"sweep=s99", 404, "sweep"},
      {"sweep=s1&state=queued", 422, "state"},   {"sweep=s1&state=frozen", 422, "state"},
      {"phi=abc", 400, "phi"},                   {"sweep=s1&threshold=0", 422, "threshold"},
      {"sweep=s1&filter=median", 422, "filter"}, {"sweep=s1&per=run&per=snapshot", 400, "per"},
  };
  for (const auto& k : cases) {
    auto r = c.get("/v1/export?" + k.query);
    EXPECT_EQ(r.status, k.status) << k.query << ": " << r.body;
    EXPECT_EQ(r.json()["field"], k.field) << k.query;
    EXPECT_FALSE(r.json().value("allowed", std::string()).empty()) << k.query;
  }
}

}  // namespace

// Stress runs export their own columns: per snapshot the accumulated strain, the box's shear rate and the
// imposed stress; per run the mean shear rate, the final strain, the arrest and the start-up, each the stored
// result's number; the data dictionary lists them with their units.
TEST(ExportStress, StressRunsCarryTheirSnapshotAndSummaryFields) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  std::vector<std::string> ids;
  for (double stress : {0.02, 0.3}) {
    auto r = c.post_json("/v1/runs", {{"protocol", "stress"}, {"phi", 0.8}, {"eps", 0.05}, {"L", 8}, {"seed", 1},
                                      {"stress", stress}, {"time", 30}, {"time_skip", 5}, {"snapshots", 4},
                                      {"arrest_window", 10}});
    ASSERT_EQ(r.status, 202) << r.body;
    ids.push_back(r.json()["id"]);
  }
  for (const auto& id : ids) wait_state(c, id, {"done"});

  auto snaps = c.get("/v1/export?protocol=stress&format=jsonl");
  ASSERT_EQ(snaps.status, 200) << snaps.body;
  auto lines = split(snaps.body, "\n");
  lines.pop_back();
  ASSERT_EQ(lines.size(), 2u * 4);
  for (const auto& line : lines) {
    const auto row = nlohmann::json::parse(line);
    const auto result = c.get("/v1/runs/" + row["run_id"].get<std::string>() + "/result").json();
    const auto& s = result["snapshots"][row["snapshot"].get<int>()];
    EXPECT_EQ(row["stress"], result["params"]["stress"]) << "the run parameter";
    EXPECT_EQ(row["snapshot_shear_rate"], s["shear_rate"]) << line;
    EXPECT_EQ(row["stress_target"], s["stress_target"]) << line;
    EXPECT_EQ(row["snapshot_strain"], s["strain"]) << line;
    EXPECT_EQ(row["snapshot_time"], s["time"]) << line;
    EXPECT_EQ(row["energy_work_shear"], s["energy"]["work_shear"]) << line;
    EXPECT_FALSE(row.contains("accepted") || row.contains("force") || row.contains("shear_rate")) << line;
  }
  auto runs = c.get("/v1/export?protocol=stress&per=run&format=jsonl");
  ASSERT_EQ(runs.status, 200) << runs.body;
  lines = split(runs.body, "\n");
  lines.pop_back();
  ASSERT_EQ(lines.size(), 2u);
  std::set<bool> arrested;
  for (const auto& line : lines) {
    const auto row = nlohmann::json::parse(line);
    const auto summary = c.get("/v1/runs/" + row["run_id"].get<std::string>() + "/result").json()["summary"];
    EXPECT_EQ(row["shear_rate_mean"], summary["shear_rate_mean"]) << line;
    EXPECT_EQ(row["run_strain"], summary["strain"]) << line;
    EXPECT_EQ(row["arrest_arrested"], summary["arrest"]["arrested"]) << line;
    EXPECT_EQ(row["arrest_time"], summary["arrest"]["time"]) << line;
    EXPECT_EQ(row["arrest_stress"], summary["arrest"]["stress"]) << line;
    EXPECT_EQ(row["startup_started"], summary["startup"]["started"]) << line;
    EXPECT_EQ(row["startup_time"], summary["startup"]["time"]) << line;
    EXPECT_EQ(row["startup_stress"], summary["startup"]["stress"]) << line;
    EXPECT_FALSE(row.contains("arrest_force") || row.contains("nu_measured") || row.contains("V_mean")) << line;
    arrested.insert(row["arrest_arrested"].get<bool>());
  }
  EXPECT_EQ(arrested, (std::set<bool>{false, true})) << "0.02 arrests, 0.3 flows";
  // Without protocol the stress runs are the only ones: their columns.
  auto only = c.get("/v1/export?per=run");
  ASSERT_EQ(only.status, 200) << only.body;
  EXPECT_EQ(csv_rows(only.body)[0], csv_rows(c.get("/v1/export?protocol=stress&per=run").body)[0]);
  auto meta = c.get("/v1/export?protocol=stress&format=json-meta").json();
  EXPECT_EQ(meta["protocol"], "stress");
  EXPECT_EQ(meta["acceptance"], nullptr);

  std::map<std::string, std::string> units;
  for (const char* per : {"snapshot", "run"}) {
    const auto dict = c.get(std::string("/v1/export/columns?protocol=stress&per=") + per).json();
    for (const auto& col : dict["columns"]) units[col["name"]] = col["unit"];
  }
  EXPECT_EQ(units.at("snapshot_shear_rate"), "1/tau");
  EXPECT_EQ(units.at("stress_target"), "F_c/D");
  EXPECT_EQ(units.at("shear_rate_mean"), "1/tau");
  EXPECT_EQ(units.at("arrest_stress"), "F_c/D");
  EXPECT_EQ(units.at("startup_time"), "tau");
  EXPECT_EQ(units.count("arrest_force"), 0u);

  // A shear run beside them: a selection of several protocols is refused, naming every protocol.
  auto shear = c.post_json("/v1/runs", tiny_run());
  ASSERT_EQ(shear.status, 202) << shear.body;
  wait_state(c, shear.json()["id"], {"done"});
  auto mixed = c.get("/v1/export?per=run");
  EXPECT_EQ(mixed.status, 422) << mixed.body;
  EXPECT_EQ(mixed.json()["field"], "protocol");
  EXPECT_EQ(mixed.json()["allowed"], "shear, cosine, stress") << mixed.body;
}
