// The Fit and ShearBands documents as values: fit_point and shear_bands on fixed digests write exactly
// the documents in data/ (made by the code that built the JSON field by field, so a field renamed, lost,
// added or computed differently fails here); from_json reads every document back to the same JSON;
// from_json names the field it refuses; the report, the bands table and the CSV print from the types
// exactly what data/reports.json holds for the daemon's answers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "wetgran/analysis.h"
#include "wetgran/report/fit_report.h"
#include "wetgran/run/run_spec.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

json fixture(const std::string& name) {
  std::ifstream in(std::string(WETGRAN_ANALYSIS_DATA) + "/" + name);
  if (!in) throw std::runtime_error("cannot open fixture " + name);
  return json::parse(in);
}

wa::FitOptions options_of(const json& o) {
  wa::FitOptions opt;
  opt.filter = wa::filter_options_from_json(o["filter"]);
  opt.bootstrap_replicas = o["bootstrap_replicas"];
  opt.bootstrap_seed = o["bootstrap_seed"];
  opt.shear_rate_min = o["shear_rate_min"];
  if (!o["shear_rate_max"].is_null()) opt.shear_rate_max = o["shear_rate_max"];
  opt.skip_sparse_rates = o["skip_sparse_rates"];
  opt.mix_options = o.value("mix_options", false);
  return opt;
}

std::vector<wa::RunDigest> digests_of(const json& list) {
  std::vector<wa::RunDigest> out;
  for (const auto& d : list) out.push_back(wa::digest_from_json(d));
  return out;
}

std::string field_refused(const json& doc, const std::function<wa::Fit(const json&)>& read) {
  try {
    read(doc);
  } catch (const wetgran::ValidationError& e) {
    return e.field();
  }
  return "(accepted)";
}

}  // namespace

TEST(Documents, FitPointWritesTheFixedDocuments) {
  const json fits = fixture("fit_documents.json");
  ASSERT_EQ(fits["cases"].size(), 4u);
  for (const auto& c : fits["cases"]) {
    const json doc = wa::to_json(wa::fit_point(digests_of(c["digests"]), options_of(c["options"])));
    EXPECT_EQ(doc, c["fit"]) << c["name"];
    EXPECT_EQ(doc.dump(), c["fit"].dump()) << c["name"];
  }
}

TEST(Documents, ShearBandsWritesTheFixedDocuments) {
  const json bands = fixture("shear_band_documents.json");
  ASSERT_EQ(bands["cases"].size(), 2u);
  for (const auto& c : bands["cases"]) {
    const json doc = wa::to_json(wa::shear_bands(digests_of(c["digests"]), wa::filter_options_from_json(c["filter"]),
                                                 c.value("mix_options", false)));
    EXPECT_EQ(doc.dump(), c["shear_bands"].dump()) << c["name"];
  }
}

TEST(Documents, FitRoundTripsThroughTheType) {
  const json fits = fixture("fit_documents.json");
  ASSERT_FALSE(fits["cases"].empty());
  for (const auto& c : fits["cases"]) {
    const json& doc = c["fit"];
    EXPECT_EQ(wa::to_json(wa::fit_from_json(doc)).dump(), doc.dump()) << c["name"];
  }
  // The forms no fixed case reaches: a failed Herschel-Bulkley fit and a note on the cost projection.
  json doc = fixture("fit_documents.json")["cases"][0]["fit"];
  doc["components"]["yy"]["herschel_bulkley"] = {{"model", "a + K*shear_rate^n"}, {"error", "singular"}};
  doc["error_vs_cpu"]["note"] = "needs 2 seeds";
  doc["error_vs_cpu"]["coefficient"] = nullptr;
  EXPECT_EQ(wa::to_json(wa::fit_from_json(doc)).dump(), doc.dump());
}

TEST(Documents, ShearBandsRoundTripThroughTheType) {
  const json bands = fixture("shear_band_documents.json");
  ASSERT_FALSE(bands["cases"].empty());
  for (const auto& c : bands["cases"]) {
    const json& doc = c["shear_bands"];
    EXPECT_EQ(wa::to_json(wa::shear_bands_from_json(doc)).dump(), doc.dump()) << c["name"];
  }
}

TEST(Documents, DaemonAnswersRoundTripThroughTheTypes) {
  const json reports = fixture("reports.json");
  ASSERT_FALSE(reports["fit_tables"].empty());
  for (const auto& t : reports["fit_tables"])
    EXPECT_EQ(wa::to_json(wa::fit_answer_from_json(t["answer"])).dump(), t["answer"].dump()) << t["name"];
  for (const auto& b : reports["bands"])
    EXPECT_EQ(wa::to_json(wa::shear_bands_answer_from_json(b["answer"])).dump(), b["answer"].dump()) << b["name"];
  json empty = {{"points", json::array()}, {"runs_done", 0}, {"eps", 0.05}, {"L", 20.0},
                {"filter", wa::filter_echo_json({})}, {"missing", json::array()}, {"complete", true}};
  EXPECT_EQ(wa::to_json(wa::shear_bands_answer_from_json(empty)).dump(), empty.dump());
}

TEST(Documents, FromJsonNamesTheFieldItRefuses) {
  const json good = fixture("fit_documents.json")["cases"][0]["fit"];
  auto with = [&](const json::json_pointer& at, const json& v) {
    json d = good;
    d[at] = v;
    return d;
  };
  EXPECT_EQ(field_refused(with("/components/xy/points/2/stderr"_json_pointer, "x"), wa::fit_from_json),
            "components.xy.points[2].stderr");
  EXPECT_EQ(field_refused(with("/schema_version"_json_pointer, 2), wa::fit_from_json), "schema_version");
  EXPECT_EQ(field_refused(with("/theory/defined"_json_pointer, 1), wa::fit_from_json), "theory.defined");
  EXPECT_EQ(field_refused(with("/shear_rates/0/fitted"_json_pointer, true), wa::fit_from_json), "shear_rates[0].fitted");
  json no_runs = good;
  no_runs["runs"].erase("used");
  EXPECT_EQ(field_refused(no_runs, wa::fit_from_json), "runs.used");
  // A null where the document always has a number is refused too.
  EXPECT_EQ(field_refused(with("/shear_rate_window/min"_json_pointer, nullptr), wa::fit_from_json),
            "shear_rate_window.min");
}

TEST(Documents, ReportsPrintFromTheTypes) {
  const json reports = fixture("reports.json");
  ASSERT_FALSE(reports["fit_tables"].empty());
  for (const auto& t : reports["fit_tables"]) {
    wetgran::report::FitReportExtras extras;
    extras.failed = t["failed"];
    extras.cancelled = t["cancelled"];
    extras.no_fit_hint = t.value("hint", "");
    std::ostringstream out;
    wetgran::report::print_fit_table(out, wa::fit_answer_from_json(t["answer"]), extras);
    EXPECT_EQ(out.str(), t["table"].get<std::string>()) << t["name"];
  }
  const json& s = reports["fit_summary"];
  std::map<double, wetgran::report::FitReportExtras> extras;
  for (const auto& e : s["extras"]) extras[e["phi"].get<double>()] = {e["failed"], e["cancelled"], ""};
  std::ostringstream out;
  wetgran::report::print_fit_summary(out, wa::fit_answers_from_json(s["answers"]), extras);
  EXPECT_EQ(out.str(), s["table"].get<std::string>());
}
