// The daemon's own documents described by field tables (wetgran/support/document.h): stored answers (data/
// server_documents.json: GET /v1/health, GET /v1/export/columns and GET /v1/export?format=json-meta of a daemon
// whose serialisers built the JSON field by field, and a health answer with both fault episodes running) read
// back through their tables to the same bytes; a malformed one's error names its JSON path; the schema declares
// every field an answer holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "api/export_documents.h"
#include "api/health_answer.h"
#include "wetgran/validation_error.h"

namespace doc = wetgran::document;
using nlohmann::json;
using wetgran::server::ExportColumnsAnswer;
using wetgran::server::ExportMetadata;
using wetgran::server::HealthAnswer;

namespace {

json stored(const std::string& kind) {
  std::ifstream in(std::string(WG_SERVER_TEST_DATA) + "/server_documents.json");
  if (!in) throw std::runtime_error("cannot open data/server_documents.json");
  return json::parse(in).at(kind);
}

json stored_health() { return stored("health"); }

template <class T = HealthAnswer>
std::string refusal(const json& d) {
  try {
    doc::read<T>(d);
  } catch (const wetgran::ValidationError& e) {
    return e.field() + ": " + e.detail();
  }
  return "(accepted)";
}

// Every stored answer of `kind` reads back through T's table to the same bytes, and T's schema declares and
// requires each of its fields.
template <class T>
void expect_round_trips(const std::string& kind) {
  const json cases = stored(kind);
  ASSERT_EQ(cases.size(), 2u) << kind;
  const json schema = doc::json_schema<T>();
  for (const auto& c : cases) {
    const json& a = c["answer"];
    EXPECT_EQ(doc::write(doc::read<T>(a)).dump(), a.dump()) << c["name"];
    for (const auto& [k, v] : a.items()) {
      EXPECT_TRUE(schema["properties"].contains(k)) << c["name"] << ": " << k;
      EXPECT_EQ(std::count(schema["required"].begin(), schema["required"].end(), k), 1) << c["name"] << ": " << k;
    }
  }
}

}  // namespace

TEST(ServerDocuments, StoredHealthAnswersRoundTripThroughTheirTable) {
  const json cases = stored_health();
  ASSERT_EQ(cases.size(), 2u);
  const json schema = doc::json_schema<HealthAnswer>();
  for (const auto& c : cases) {
    const json& a = c["answer"];
    EXPECT_EQ(doc::write(doc::read<HealthAnswer>(a)).dump(), a.dump()) << c["name"];
    for (const auto& [k, v] : a.items()) EXPECT_TRUE(schema["properties"].contains(k)) << k;
  }
  const HealthAnswer failing = doc::read<HealthAnswer>(cases[1]["answer"]);
  EXPECT_EQ(failing.store, "write-failing");
  EXPECT_EQ(*failing.store_failed_writes, 3u);
  EXPECT_EQ(failing.runs.at("done"), 7);
  const HealthAnswer fresh = doc::read<HealthAnswer>(cases[0]["answer"]);
  EXPECT_FALSE(fresh.store_reason.has_value());
  EXPECT_FALSE(fresh.worker_failed_starts.has_value());
  // The episode's fields are not required: a daemon without a fault writes none of them.
  for (const auto& k : {"store_reason", "store_failing_since", "store_failed_writes", "worker_reason"})
    EXPECT_EQ(std::count(schema["required"].begin(), schema["required"].end(), k), 0) << k;
}

TEST(ServerDocuments, MalformedHealthAnswersNameTheJsonPath) {
  json a = stored_health()[1]["answer"];
  json bad = a;
  bad["store"] = "broken";
  EXPECT_EQ(refusal(bad), "store: must be \"ok\" or \"write-failing\", got \"broken\"");
  bad = a;
  bad["runs"]["done"] = "7";
  EXPECT_EQ(refusal(bad), "runs.done: must be an integer, got string");
  bad = a;
  bad["workers"] = -1;
  EXPECT_EQ(refusal(bad), "workers: must be a non-negative integer, got -1");
  bad = a;
  bad["status"] = "degraded";
  EXPECT_EQ(refusal(bad), "status: must be \"ok\", got \"degraded\"");
  bad = a;
  bad.erase("uptime_seconds");
  EXPECT_EQ(refusal(bad), "uptime_seconds: is missing");
}

TEST(ServerDocuments, StoredExportDictionariesAndMetadataRoundTripThroughTheirTables) {
  expect_round_trips<ExportColumnsAnswer>("export_columns");
  expect_round_trips<ExportMetadata>("export_metadata");
  const ExportMetadata cosine = doc::read<ExportMetadata>(stored("export_metadata")[1]["answer"]);
  EXPECT_EQ(cosine.protocol, wetgran::Protocol::Cosine);
  EXPECT_EQ(cosine.per, wetgran::server::ExportPer::Run);
  EXPECT_FALSE(cosine.acceptance.has_value());  // null: cosine runs are not judged
  const ExportMetadata shear = doc::read<ExportMetadata>(stored("export_metadata")[0]["answer"]);
  ASSERT_TRUE(shear.acceptance.has_value());
  EXPECT_EQ(shear.selection.at("eps"), "0.05");
  // Every protocol the daemon runs is a word of the schema (stress too).
  EXPECT_EQ(doc::json_schema<ExportColumnsAnswer>()["properties"]["protocol"]["enum"],
            json({"shear", "cosine", "stress"}));
}

TEST(ServerDocuments, MalformedExportDocumentsNameTheJsonPath) {
  json cols = stored("export_columns")[0]["answer"];
  cols["per"] = "row";
  EXPECT_EQ(refusal<ExportColumnsAnswer>(cols), "per: must be \"snapshot\" or \"run\", got \"row\"");
  cols = stored("export_columns")[0]["answer"];
  cols["columns"][2].erase("unit");
  EXPECT_EQ(refusal<ExportColumnsAnswer>(cols), "columns[2].unit: is missing");
  json meta = stored("export_metadata")[0]["answer"];
  meta["acceptance"]["window"] = "no";
  EXPECT_EQ(refusal<ExportMetadata>(meta), "acceptance.window: must be true or false, got string");
  meta = stored("export_metadata")[0]["answer"];
  meta["selection"]["eps"] = 0.05;
  EXPECT_EQ(refusal<ExportMetadata>(meta), "selection.eps: must be a string, got number");
  meta["kind"] = "export";
  EXPECT_EQ(refusal<ExportMetadata>(meta), "kind: must be \"export_metadata\", got \"export\"");
}
