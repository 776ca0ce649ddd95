// The helpers of common/include/wetgran/support: the identity hash (the same 16 hex digits as the run ids
// already stored), atomic file writes (the target is whole or untouched), the CPU clocks, printable text for
// error messages, and the exact integer ranges.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/field_range.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/atomic_file.h"
#include "wetgran/support/cpu_clock.h"
#include "wetgran/support/fnv1a.h"
#include "wetgran/support/printable_text.h"
#include "wetgran/validation_error.h"

namespace fs = std::filesystem;
using namespace wetgran;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wg_support_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Fnv1a, KnownValues) {
  EXPECT_EQ(support::fnv1a_hex(""), "14650fb0739d0383");  // the start value itself
  EXPECT_EQ(support::fnv1a_hex("wetgran"), "b4f18274b1b3dff3");
  EXPECT_EQ(support::fnv1a(""), 1469598103934665603ULL);
  EXPECT_EQ(support::fnv1a_hex(std::string("a\0b", 3)).size(), 16u);
  EXPECT_NE(support::fnv1a_hex(std::string("a\0b", 3)), support::fnv1a_hex("a"));  // every byte counts
}

TEST(Fnv1a, IsTheRunIdentityHash) {
  const std::vector<nlohmann::json> specs = {{{"phi", 0.7}, {"eps", 0.02}, {"shear_rate", 0.1}},
                                             {{"phi", 0.81}, {"eps", 0.0}, {"shear_rate", 1e-3}, {"seed", 9}},
                                             {{"phi", 0.75}, {"eps", 0.05}, {"shear_rate", 0.3}, {"L", 12}}};
  for (const auto& j : specs) {
    const RunSpec s = run_spec_from_json(j);
    EXPECT_EQ(support::fnv1a_hex(canonical_string(s)), spec_hash(s)) << j.dump();
  }
}

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporaryFile) {
  const fs::path d = fresh_dir("write");
  support::write_atomically(d / "a.json", "{\"x\": 1}");
  EXPECT_EQ(slurp(d / "a.json"), "{\"x\": 1}");
  support::write_atomically(d / "a.json", "second");
  EXPECT_EQ(slurp(d / "a.json"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(AtomicFile, FailureThrowsAndLeavesTheTargetAndNoTemporaryFile) {
  const fs::path d = fresh_dir("fail");
  EXPECT_THROW(support::write_atomically(d / "missing" / "a.json", "x"), std::exception);
  // A directory in the target's place: the temporary file is written, the rename fails.
  fs::create_directory(d / "target");
  fs::create_directory(d / "target" / "inside");
  EXPECT_THROW(support::write_atomically(d / "target", "x"), std::exception);
  EXPECT_TRUE(fs::is_directory(d / "target" / "inside"));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 0u) << "the temporary file is removed";
  fs::remove_all(d);
}

TEST(CpuClock, ThreadClockCountsWorkAndRusageAddsUserAndSystem) {
  const double t0 = support::thread_cpu_seconds();
  volatile double x = 0;
  for (int i = 0; i < 20'000'000; ++i) x = x + 1e-9 * i;
  EXPECT_GT(support::thread_cpu_seconds(), t0);
  rusage ru{};
  ru.ru_utime = {2, 500000};
  ru.ru_stime = {1, 250000};
  EXPECT_DOUBLE_EQ(support::cpu_seconds(ru), 3.75);
}

TEST(PrintableText, EscapesControlsAndBytesThatAreNotUtf8) {
  using support::printable_text;
  EXPECT_EQ(printable_text("phi"), "phi");
  EXPECT_EQ(printable_text(std::string("a\0b", 3)), "a\\u0000b");
  EXPECT_EQ(printable_text("\x01\t\n\x1f\x7f"), "\\u0001\t\n\\u001f\\u007f");
  EXPECT_EQ(printable_text("\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), "\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
  EXPECT_EQ(printable_text("\xff\xc3"), "\\xff\\xc3");                 // not UTF-8; a sequence cut short
  EXPECT_EQ(printable_text("\xc0\xaf\xed\xa0\x80"), "\\xc0\\xaf\\xed\\xa0\\x80");  // overlong; a surrogate
}

TEST(PrintableText, AValidationErrorWithANulInItsFieldKeepsItsWholeMessage) {
  const ValidationError e(std::string("\0x", 2), "is not a known run parameter", "the names");
  EXPECT_EQ(std::string(e.what()), "\\u0000x: is not a known run parameter (allowed: the names)");
  EXPECT_EQ(e.field(), std::string("\0x", 2));
}

TEST(FieldRange, IntegersAreComparedExactly) {
  const FieldRange seeds{0, 9007199254740992.0};  // [0, 2^53]
  EXPECT_TRUE(seeds.contains_integer(std::uint64_t{9007199254740992}));
  EXPECT_FALSE(seeds.contains_integer(std::uint64_t{9007199254740993}));
  EXPECT_FALSE(seeds.contains_integer(std::numeric_limits<std::uint64_t>::max()));
  EXPECT_TRUE(seeds.contains_integer(std::int64_t{0}));
  EXPECT_FALSE(seeds.contains_integer(std::int64_t{-1}));
  EXPECT_FALSE(seeds.contains_integer(std::numeric_limits<std::int64_t>::min()));
  const FieldRange open{-2.5, 3, true, true};  // (-2.5, 3)
  EXPECT_TRUE(open.contains_integer(std::int64_t{-2}));
  EXPECT_FALSE(open.contains_integer(std::int64_t{-3}));
  EXPECT_FALSE(open.contains_integer(std::uint64_t{3}));
  EXPECT_TRUE(open.contains_integer(std::uint64_t{2}));
  const FieldRange half{0.5, 1e30};
  EXPECT_FALSE(half.contains_integer(std::uint64_t{0}));
  EXPECT_TRUE(half.contains_integer(std::numeric_limits<std::uint64_t>::max()));
}
