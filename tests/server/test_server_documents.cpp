// The daemon's own documents described by field tables (wetgran/support/document.h): stored answers (data/
// server_documents.json: GET /v1/health, GET /v1/export/columns, GET /v1/export?format=json-meta, the study
// documents of POST /v1/studies, GET /v1/studies and GET /v1/studies/{id}, and GET /v1/runs/{id}/acceptance of
// a daemon whose serialisers built the JSON field by field, and a health answer with both fault episodes
// running) read back through their tables to the same bytes; a malformed one's error names its JSON path; the
// schema declares every field an answer holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "api/acceptance_answer.h"
#include "api/export_documents.h"
#include "api/health_answer.h"
#include "api/study_answers.h"
#include "wetgran/validation_error.h"

namespace doc = wetgran::document;
using nlohmann::json;
using wetgran::server::AcceptanceAnswer;
using wetgran::server::CriticalStudyAnswer;
using wetgran::server::ExportColumnsAnswer;
using wetgran::server::SigmaAStudyAnswer;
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

// Every stored answer of `kind` reads back through T's table to the same bytes; T's schema declares each of its
// fields and requires none it lacks.
template <class T>
void expect_answers_round_trip(const std::string& kind, std::size_t n) {
  const json cases = stored(kind);
  ASSERT_EQ(cases.size(), n) << kind;
  const json schema = doc::json_schema<T>();
  for (const auto& c : cases) {
    const json& a = c["answer"];
    EXPECT_EQ(doc::write(doc::read<T>(a)).dump(), a.dump()) << c["name"];
    for (const auto& [k, v] : a.items()) EXPECT_TRUE(schema["properties"].contains(k)) << c["name"] << ": " << k;
    for (const auto& k : schema["required"]) EXPECT_TRUE(a.contains(k)) << c["name"] << ": " << k;
  }
}

}  // namespace

TEST(ServerDocuments, StoredStudyDocumentsRoundTripThroughTheirTables) {
  expect_answers_round_trip<SigmaAStudyAnswer>("sigma_a_study", 3);
  expect_answers_round_trip<CriticalStudyAnswer>("critical_study", 4);
  const json sigma = stored("sigma_a_study"), critical = stored("critical_study");
  const SigmaAStudyAnswer met = doc::read<SigmaAStudyAnswer>(sigma[1]["answer"]);
  EXPECT_EQ(met.state, wetgran::StudyState::Met);
  EXPECT_EQ(met.target_kind, wetgran::analysis::StudyTargetKind::Absolute);
  ASSERT_TRUE(met.sigma_a.has_value());
  EXPECT_EQ(*met.sigma_a, sigma[1]["answer"]["estimate"]["sigma_a"].get<double>());
  ASSERT_TRUE(met.runs.has_value());
  EXPECT_EQ(met.runs->size(), 9u);
  EXPECT_FALSE(doc::read<SigmaAStudyAnswer>(sigma[2]["answer"]).counts.has_value());  // the list has no runs
  const SigmaAStudyAnswer posted = doc::read<SigmaAStudyAnswer>(sigma[0]["answer"]);
  EXPECT_TRUE(posted.estimate.is_null());
  EXPECT_FALSE(posted.sigma_a.has_value());

  const CriticalStudyAnswer fresh = doc::read<CriticalStudyAnswer>(critical[0]["answer"]);
  EXPECT_FALSE(fresh.estimate.has_value());
  EXPECT_FALSE(fresh.bracket.has_value());
  EXPECT_TRUE(fresh.forces.empty());
  const CriticalStudyAnswer open = doc::read<CriticalStudyAnswer>(critical[1]["answer"]);
  ASSERT_TRUE(open.estimate.has_value());
  EXPECT_FALSE(open.estimate->defined);
  EXPECT_FALSE(open.F_c.has_value());
  const CriticalStudyAnswer done = doc::read<CriticalStudyAnswer>(critical[2]["answer"]);
  ASSERT_TRUE(done.bracket.has_value() && done.estimate.has_value());
  EXPECT_LT(done.bracket->lo, done.bracket->hi);
  EXPECT_EQ(done.bracket->lo, done.estimate->lo);
  EXPECT_EQ(*done.F_c, done.estimate->F_c);
  EXPECT_EQ(*done.converged_hold, *done.hold);
  EXPECT_FALSE(done.forces.empty());
  // The kinds' components: each study's kind is a constant of its own.
  EXPECT_EQ(doc::json_schema<CriticalStudyAnswer>()["properties"]["kind"]["const"], "critical_force");
  EXPECT_EQ(doc::json_schema<SigmaAStudyAnswer>()["properties"]["kind"]["const"], "sigma_a");
}

TEST(ServerDocuments, MalformedStudyDocumentsNameTheJsonPath) {
  json s = stored("critical_study")[2]["answer"];
  s["estimate"]["lo"] = "low";
  EXPECT_EQ(refusal<CriticalStudyAnswer>(s), "estimate.lo: must be a number or null, got string");
  s = stored("critical_study")[2]["answer"];
  s["forces"][1].erase("observed_to");
  EXPECT_EQ(refusal<CriticalStudyAnswer>(s), "forces[1].observed_to: is missing");
  s["kind"] = "sigma_a";
  EXPECT_EQ(refusal<CriticalStudyAnswer>(s), "kind: must be \"critical_force\", got \"sigma_a\"");
  json t = stored("sigma_a_study")[1]["answer"];
  t["target"]["kind"] = "sigma_a_err";
  EXPECT_EQ(refusal<SigmaAStudyAnswer>(t),
            "target.kind: must be \"sigma_a_rel_err\" or \"sigma_a_abs_err\", got \"sigma_a_err\"");
  t = stored("sigma_a_study")[1]["answer"];
  t["state"] = "paused";
  EXPECT_EQ(refusal<SigmaAStudyAnswer>(t),
            "state: must be \"running\", \"met\", \"budget_spent\", \"out_of_reach\", \"model_rejected\" or "
            "\"cancelled\", got \"paused\"");
  t.erase("decisions");
  t["state"] = "met";
  EXPECT_EQ(refusal<SigmaAStudyAnswer>(t), "decisions: is missing");
}

// The daemon writes the acceptance answer a verdict at a time: the same bytes as the table's writer.
TEST(ServerDocuments, StoredAcceptanceAnswersRoundTripAndAreWrittenAVerdictAtATime) {
  expect_answers_round_trip<AcceptanceAnswer>("acceptance", 2);
  for (const auto& c : stored("acceptance")) {
    const AcceptanceAnswer a = doc::read<AcceptanceAnswer>(c["answer"]);
    ASSERT_FALSE(a.snapshots.empty());
    AcceptanceAnswer head = a;
    head.snapshots.clear();
    EXPECT_EQ(wetgran::server::acceptance_text(head, a.snapshots.size(), [&a](std::size_t i) { return a.snapshots[i]; }),
              c["answer"].dump())
        << c["name"];
    EXPECT_EQ(a.total, a.accepted + a.rejected);
  }
  const AcceptanceAnswer window = doc::read<AcceptanceAnswer>(stored("acceptance")[1]["answer"]);
  EXPECT_EQ(window.skipped, 1);
  EXPECT_FALSE(window.snapshots[0].judged);
  EXPECT_TRUE(window.snapshots[0].v_y.empty());  // not judged: no profile
  EXPECT_TRUE(window.filter.use_window);
  EXPECT_EQ(window.stripes.x.size(), 10u);
}

TEST(ServerDocuments, MalformedAcceptanceAnswersNameTheJsonPath) {
  json a = stored("acceptance")[0]["answer"];
  a["snapshots"][2]["judged"] = "yes";
  EXPECT_EQ(refusal<AcceptanceAnswer>(a), "snapshots[2].judged: must be true or false, got string");
  a = stored("acceptance")[0]["answer"];
  a["snapshots"][1].erase("deviation");
  EXPECT_EQ(refusal<AcceptanceAnswer>(a), "snapshots[1].deviation: is missing");
  a = stored("acceptance")[0]["answer"];
  a["stripes"]["x"][3] = "left";
  EXPECT_EQ(refusal<AcceptanceAnswer>(a), "stripes.x[3]: must be a number or null, got string");
  a = stored("acceptance")[0]["answer"];
  a["filter"]["mode"] = "global";
  EXPECT_EQ(refusal<AcceptanceAnswer>(a).substr(0, 12), "filter.mode:");
}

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
