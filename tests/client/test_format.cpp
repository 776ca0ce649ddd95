// Numbers, uncertainties, durations, tables and progress bars (format.h, table.h, progress_bar.h).
#include <gtest/gtest.h>

#include <sstream>

#include "format.h"
#include "progress_bar.h"
#include "run_status.h"
#include "table.h"

using namespace wgclient;

TEST(Format, ValueWithErrorRoundsTheErrorToTwoDigits) {
  EXPECT_EQ(value_err(0.09123, 0.00314), "0.0912 ± 0.0031");
  EXPECT_EQ(value_err(6.1234, 0.41), "6.12 ± 0.41");
  EXPECT_EQ(value_err(27.3, 2.5), "27.3 ± 2.5");
}

TEST(Format, ValueWithMissingPieces) {
  EXPECT_EQ(value_err(nlohmann::json(), nlohmann::json(0.1)), "-");
  EXPECT_EQ(value_err(nlohmann::json(0.5), nlohmann::json()), "0.5");
  EXPECT_EQ(value_err(1.0, 0.0), "1 ± 0");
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
