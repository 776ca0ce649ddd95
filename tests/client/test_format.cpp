// Numbers, uncertainties, durations, tables and progress bars (format.h: the project's report formats,
// progress_bar.h), the fit report both programs print, and the nearest-name search of the command lines.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "bands_report.h"
#include "format.h"
#include "progress_bar.h"
#include "run_status.h"
#include "wetgran/support/edit_distance.h"
#include "wetgran/report/fit_report.h"

using namespace wgclient;

TEST(Format, ValueWithErrorRoundsTheErrorToTwoDigits) {
  EXPECT_EQ(value_err(0.09123, 0.00314), "0.0912 ± 0.0031");
  EXPECT_EQ(value_err(6.1234, 0.41), "6.12 ± 0.41");
  EXPECT_EQ(value_err(27.3, 2.5), "27.3 ± 2.5");
}

TEST(Format, ValueWithErrorRoundsWhereTheErrorCarriesOrIsLarge) {
  EXPECT_EQ(value_err(0.0799, 0.05535), "0.080 ± 0.055");
  EXPECT_EQ(value_err(0.5, 0.0996), "0.50 ± 0.10");       // 0.0996 rounds to 0.10: two digits, not 0.100
  EXPECT_EQ(value_err(12345.0, 567.0), "12350 ± 570");    // the error's second digit is the tens
  EXPECT_EQ(value_err(1234.4, 56.0), "1234 ± 56");
  EXPECT_EQ(value_err(-0.0001, 0.05), "0.000 ± 0.050");   // rounds to zero: no sign
  EXPECT_EQ(value_err(0.09123, -0.00314), "0.0912 ± 0.0031");
}

TEST(Format, ValueWithErrorUsesOneExponentForTinyAndHugeNumbers) {
  EXPECT_EQ(value_err(1.23e-5, 4e-7), "(1.230 ± 0.040)e-05");
  EXPECT_EQ(value_err(2.5e7, 3e5), "(2.500 ± 0.030)e+07");
}

TEST(Format, ValueWithMissingPieces) {
  EXPECT_EQ(value_err(nlohmann::json(), nlohmann::json(0.1)), "-");
  EXPECT_EQ(value_err(nlohmann::json(0.5), nlohmann::json()), "0.5");
  EXPECT_EQ(value_err(1.0, 0.0), "1 ± 0");
  EXPECT_EQ(value_err(0.5, NAN), "0.5");
  EXPECT_EQ(value_err(0.5, INFINITY), "0.5 ± inf");
  EXPECT_EQ(value_err(NAN, 0.1), "-");
  EXPECT_EQ(value_err(INFINITY, 0.1), "inf");
}

TEST(Format, Durations) {
  EXPECT_EQ(duration(0.016), "16ms");
  EXPECT_EQ(duration(4.25), "4.2s");
  EXPECT_EQ(duration(42.0), "42s");
  EXPECT_EQ(duration(185.0), "3m05s");
  EXPECT_EQ(duration(7440.0), "2h04m");
  EXPECT_EQ(duration(nlohmann::json()), "-");
}

TEST(Format, CellsReadBackAsTheSameDouble) {
  const double x = 0.1 + 0.2;
  EXPECT_EQ(std::stod(cell(nlohmann::json(x))), x);
  EXPECT_EQ(cell(nlohmann::json()), "");
  EXPECT_EQ(cell(nlohmann::json("a,b")), "a,b");
  EXPECT_EQ(cell(nlohmann::json(7)), "7");
}

TEST(Format, Percent) {
  EXPECT_EQ(percent(0.5), "50%");
  EXPECT_EQ(percent(1.0), "100%");
  EXPECT_EQ(percent(1.7), "100%");
}

TEST(ProgressBar, FillsProportionally) {
  EXPECT_EQ(progress_bar(0.0, 10), "[..........]");
  EXPECT_EQ(progress_bar(0.5, 10), "[#####.....]");
  EXPECT_EQ(progress_bar(1.0, 10), "[##########]");
  EXPECT_EQ(progress_bar(2.0, 4), "[####]");
  EXPECT_EQ(progress_bar(-1.0, 4), "[....]");
}

TEST(ProgressBar, LiveBlockRedrawsInPlace) {
  std::ostringstream out;
  LiveBlock b(out);
  b.draw(std::vector<std::string>{"a", "b"});
  b.draw(std::vector<std::string>{"c"});
  b.clear();
  // Second draw moves up the 2 lines of the first; clear moves up the 1 line of the second.
  EXPECT_NE(out.str().find("\x1b[2F"), std::string::npos);
  EXPECT_NE(out.str().find("\x1b[1F\x1b[J"), std::string::npos);
}

TEST(Table, PadsColumnsAndAlignsNumbersRight) {
  Table t({{"ID"}, {"N", Table::Align::Right}, {"NOTE"}});
  t.add_row({"a", "1", "x"});
  t.add_row({"bbb", "100"});
  EXPECT_EQ(t.str(), "ID     N  NOTE\na      1  x\nbbb  100\n");
}

TEST(Table, CountsUtf8AsOneColumn) {
  Table t({{"V", Table::Align::Right}});
  t.add_row({"1 ± 2"});
  t.add_row({"10000"});
  EXPECT_EQ(t.str(), "    V\n1 ± 2\n10000\n");
}

TEST(Table, RejectsTooManyCells) {
  Table t({{"A"}});
  EXPECT_THROW(t.add_row({"1", "2"}), std::invalid_argument);
}

TEST(RunStatus, SlurmPendingIsShownAsPendingWithItsReason) {
  const auto rec = [](const char* executor_state) {
    nlohmann::json r = {{"id", "r1"}, {"state", "running"}, {"progress", 0.0}, {"params", nlohmann::json::object()}};
    if (executor_state) r["executor_state"] = executor_state;
    r["executor_reason"] = "BeginTime";
    return r;
  };
  EXPECT_EQ(status_of_run(rec("pending")).state, "pending (BeginTime)");
  EXPECT_TRUE(status_of_run(rec("pending")).running);  // still counted with the runs handed over
  EXPECT_EQ(status_of_run(rec("running")).state, "running");
  EXPECT_EQ(status_of_run(rec(nullptr)).state, "running");  // the local executor sends none
}

TEST(NearestName, EditDistanceCountsSwapsOfNeighboursAsOne) {
  using wetgran::edit_distance;
  EXPECT_EQ(edit_distance("strian", "strain"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", "abc"), 0u);
  EXPECT_EQ(edit_distance("--shear-rat", "--shear-rate"), 1u);
}

TEST(NearestName, NearCaseOrUniquePrefixElseNothing) {
  using wetgran::nearest_name;
  const std::vector<std::string> opts = {"--phi", "--eps", "--L", "--shear-rate", "--strain", "--strain-skip", "-q"};
  EXPECT_EQ(nearest_name("--strian", opts), "--strain");
  EXPECT_EQ(nearest_name("--l", opts), "--L");
  EXPECT_EQ(nearest_name("--shear", opts), "--shear-rate");  // the only one it begins
  EXPECT_EQ(nearest_name("--str", opts), std::nullopt);      // begins two
  EXPECT_EQ(nearest_name("-x", opts), std::nullopt);         // one edit, but nothing in common
  EXPECT_EQ(nearest_name("--frobnicate", opts), std::nullopt);
  EXPECT_EQ(wetgran::unknown_name("option", "--strian", opts), "unknown option --strian; did you mean --strain?");
  EXPECT_EQ(wetgran::unknown_name("field", "frobnicate", {"strain"}), std::nullopt);
}

TEST(FitReport, CountsRunsOutsideTheDocumentAndGivesUnits) {
  wetgran::analysis::FitAnswer a;
  a.phi = 0.7, a.eps = 0.05, a.L = 8.0;
  auto& fit = a.fit.emplace();
  fit.phi = 0.7, fit.eps = 0.05, fit.L = 8.0;
  fit.runs.total = fit.runs.ok = fit.runs.used = 9;
  fit.snapshots_accepted = 45;
  fit.sigma_a = 0.1432, fit.sigma_a_err = 0.06417;
  wetgran::report::FitReportExtras extras;
  extras.failed = 1;
  extras.cancelled = 2;
  std::ostringstream out;
  wetgran::report::print_fit_table(out, a, extras);
  const std::string text = out.str();
  EXPECT_NE(text.find("runs: 9 used of 12 (1 failed, 2 cancelled, 0 without accepted snapshots)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("sigma_a = a_xy = 0.143 ± 0.064 F_c/D"), std::string::npos) << text;
  EXPECT_NE(text.find("a = sigma(0) [F_c/D]"), std::string::npos) << text;
  EXPECT_NE(text.find("eps = 0.05 F_c D, L = 8 D"), std::string::npos) << text;
}

TEST(FitReport, NoFitPrintsTheReasonOnceWithTheHint) {
  wetgran::analysis::FitAnswer a;
  a.phi = 0.7, a.eps = 0.05, a.L = 8.0;
  a.error = "too few runs: shear rate 0.1";
  wetgran::report::FitReportExtras extras;
  extras.no_fit_hint = "(--skip-sparse leaves such shear rates out of the fit)";
  std::ostringstream out;
  wetgran::report::print_fit_table(out, a, extras);
  EXPECT_EQ(out.str(),
            "Arrest-stress fit at phi = 0.7, eps = 0.05 F_c D, L = 8 D  (filter amplitude, threshold 0.3)\n"
            "no fit: too few runs: shear rate 0.1\n"
            "  (--skip-sparse leaves such shear rates out of the fit)\n");
}

// The shear-band table and CSV print from the typed answer what the key-walking printer printed for the
// same daemon answers (tests/analysis/data/reports.json).
TEST(BandsReport, PrintsTheFixedAnswersFromTheType) {
  std::ifstream in(std::string(WETGRAN_ANALYSIS_DATA) + "/reports.json");
  ASSERT_TRUE(in);
  const nlohmann::json reports = nlohmann::json::parse(in);
  ASSERT_FALSE(reports["bands"].empty());
  for (const auto& b : reports["bands"]) {
    const auto answer = wetgran::analysis::shear_bands_answer_from_json(b["answer"]);
    std::ostringstream table, csv;
    wgclient::print_bands_table(table, answer);
    wgclient::write_bands_csv(csv, answer);
    EXPECT_EQ(table.str(), b["table"].get<std::string>()) << b["name"];
    EXPECT_EQ(csv.str(), b["csv"].get<std::string>()) << b["name"];
  }
}
