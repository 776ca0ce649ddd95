// The parameter tables: every default and example is itself allowed, names and options are unique, and a
// default-constructed RunSpec holds the table's values; the generic reader refuses what each type forbids.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run_spec.h"

using namespace wetgran;

TEST(ParameterTable, DefaultsAndExamplesAreAllowedAndNamesUnique) {
  for (const auto* table : {&run_parameters(), &analysis_options()}) {
    std::set<std::string> names, flags;
    for (const Parameter& p : *table) {
      EXPECT_TRUE(names.insert(p.name).second) << p.name;
      EXPECT_TRUE(flags.insert(p.cli_flag()).second) << p.cli_flag();
      EXPECT_FALSE(p.meaning.empty()) << p.name;
      const nlohmann::json& v = p.required() ? p.example : p.default_value;
      ASSERT_FALSE(v.is_null()) << p.name << ": a required parameter needs an example";
      EXPECT_NO_THROW(p.read(v)) << p.name << " = " << v.dump();
    }
  }
}

TEST(ParameterTable, DefaultRunSpecHoldsTheTablesValues) {
  const nlohmann::json echo = to_json(RunSpec{});
  ASSERT_EQ(echo.size(), run_parameters().size());
  for (const Parameter& p : run_parameters())
    EXPECT_EQ(echo.at(p.name), p.required() ? p.example : p.default_value) << p.name;
}

TEST(ParameterTable, ReaderRefusesWhatTheTypeForbids) {
  const Parameter& snapshots = run_parameter("snapshots");
  EXPECT_THROW(snapshots.read(1.5), ValidationError);
  EXPECT_THROW(snapshots.read("3"), ValidationError);
  EXPECT_THROW(snapshots.read(0), ValidationError);
  EXPECT_EQ(snapshots.read(3), 3);
  EXPECT_THROW(snapshots.parse_text("3.0"), ValidationError);
  const Parameter& dt = run_parameter("dt");
  EXPECT_EQ(dt.parse_text("auto"), "auto");
  EXPECT_EQ(dt.parse_text("0.001"), 0.001);
  EXPECT_THROW(dt.parse_text("fast"), ValidationError);
  EXPECT_THROW(dt.read(0.0), ValidationError);
  EXPECT_THROW(dt.parse_text("1e999"), ValidationError);  // lexed as infinity, then out of range
  const Parameter& window = analysis_option("window");
  EXPECT_EQ(window.parse_text("1"), true);
  EXPECT_THROW(window.parse_text("yes"), ValidationError);
  EXPECT_THROW(analysis_option("filter").read("median"), ValidationError);
  // Bytes that are not UTF-8 (a hostile query) are a refused value, not an error of the message itself.
  EXPECT_THROW(analysis_option("filter").parse_text("\x8c" "ocal"), ValidationError);
  const Parameter& seed = run_parameter("seed");
  EXPECT_THROW(seed.parse_text("-1"), ValidationError);
  EXPECT_THROW(seed.parse_text("18446744073709551616"), ValidationError);
  EXPECT_EQ(seed.parse_text("9007199254740992"), 9007199254740992ULL);
  try {
    run_parameter("phi").read(0.95);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "phi");
    EXPECT_EQ(e.allowed(), "[0.05, 0.9]");
  }
}
