// Lists and ranges of parameter values (range_list.h).
#include <gtest/gtest.h>

#include "errors.h"
#include "range_list.h"

using wgclient::parse_number_list;
using wgclient::parse_seeds;
using wgclient::UsageError;

TEST(RangeList, CommaList) {
  EXPECT_EQ(parse_number_list("0.7,0.74,0.78", "--phi"), (std::vector<double>{0.7, 0.74, 0.78}));
  EXPECT_EQ(parse_number_list(" 0.7 , 0.74 ", "--phi"), (std::vector<double>{0.7, 0.74}));
  EXPECT_EQ(parse_number_list("1e-2", "--shear-rate"), (std::vector<double>{0.01}));
}

TEST(RangeList, RangeIncludesStopAndRoundsToTheDecimalsGiven) {
  const auto v = parse_number_list("0.6:0.8:0.02", "--phi");
  ASSERT_EQ(v.size(), 11u);
  // Exactly the doubles that the text "0.66" etc. parse to: the daemon matches points by value.
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], std::stod("0." + std::to_string(60 + 2 * i)));
  EXPECT_EQ(v.back(), 0.8);
}

TEST(RangeList, RangeWithStepNotDividingStopsBelow) {
  EXPECT_EQ(parse_number_list("0.1:0.35:0.1", "--x"), (std::vector<double>{0.1, 0.2, 0.3}));
}

TEST(RangeList, MixOfItemsAndRanges) {
  EXPECT_EQ(parse_number_list("0.5,0.6:0.8:0.1", "--phi"), (std::vector<double>{0.5, 0.6, 0.7, 0.8}));
}

TEST(RangeList, SingleValueRange) { EXPECT_EQ(parse_number_list("0.7:0.7:0.1", "--phi"), (std::vector<double>{0.7})); }

TEST(RangeList, Errors) {
  for (const char* bad : {"", "0.7,", ",0.7", "abc", "0.8:0.6:0.1", "0.6:0.8:0", "0.6:0.8:-0.1", "0.6:0.8",
                          "0.6:0.8:0.1:1", "0.7x", "nan", "0:1e9:1"})
    EXPECT_THROW(parse_number_list(bad, "--phi"), UsageError) << bad;
}

TEST(RangeList, ErrorNamesTheOption) {
  try {
    parse_number_list("0.8:0.6:0.1", "--shear-rate");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--shear-rate"), std::string::npos);
  }
}

TEST(Seeds, CountListAndRange) {
  EXPECT_EQ(parse_seeds("4"), nlohmann::json(4));
  EXPECT_EQ(parse_seeds("1,2,5"), nlohmann::json({1, 2, 5}));
  EXPECT_EQ(parse_seeds("3:6"), nlohmann::json({3, 4, 5, 6}));
  EXPECT_EQ(parse_seeds("0:4:2"), nlohmann::json({0, 2, 4}));
}

TEST(Seeds, Errors) {
  for (const char* bad : {"0", "-1", "1.5", "1,x", "", "2,-3"}) EXPECT_THROW(parse_seeds(bad), UsageError) << bad;
}

TEST(RangeList, ValueListKeepsTheParametersWordsAndExpandsTheRest) {
  using wgclient::parse_value_list;
  EXPECT_EQ(parse_value_list("none,0.1,0.2:0.4:0.1", "--force-start", {"none"}),
            nlohmann::json({"none", 0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(parse_value_list("0.01", "--force-amplitude", {}), nlohmann::json({0.01}));
  for (const char* bad : {"", "none,", "nothing", "0.1,auto"})
    EXPECT_THROW(parse_value_list(bad, "--force-start", {"none"}), UsageError) << bad;
  EXPECT_THROW(parse_value_list("none", "--force-amplitude", {}), UsageError);  // not a word of this parameter
}
