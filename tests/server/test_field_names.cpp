// Field names and integers as a hostile client sends them, through a real daemon over HTTP: a key that holds a
// NUL (or other control characters) gets a problem whose detail is the whole message, naming the key; the seed
// is compared as an integer, so 2^53 + 1 is refused although it is 2^53 as a double.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_support.h"

using namespace wgtest;

namespace {

const std::map<std::string, std::string> kJsonContent = {{"Content-Type", "application/json"}};

// The input the JSON readers' fuzz target once reported (fuzz/regressions/fuzz_json_readers/).
std::string fuzz_finding() {
  std::ifstream in(std::string(WG_FUZZ_REGRESSIONS) + "/fuzz_json_readers/nul-in-unknown-key.json", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The problem of a refused request, with the checks every problem passes: a non-empty detail.
nlohmann::json problem(const Client& c, const std::string& target, const std::string& body, int status) {
  const Response r = c.request("POST", target, body, kJsonContent);
  EXPECT_EQ(r.status, status) << r.body;
  const nlohmann::json p = nlohmann::json::parse(r.body, nullptr, false);
  EXPECT_TRUE(p.is_object()) << r.body;
  if (!p.is_object()) return nlohmann::json::object();
  EXPECT_TRUE(p["detail"].is_string() && !p["detail"].get<std::string>().empty()) << r.body;
  return p;
}

}  // namespace

TEST(FieldNames, AKeyWithANulGetsTheWholeDetail) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const std::string body = fuzz_finding();
  ASSERT_NE(body.find("\\u0000"), std::string::npos) << "the regression input is missing";
  const std::string key = std::string(1, '\0') + "00000000000000000u00e9";
  // The key is first (nlohmann keeps keys sorted) and is named as given; the message shows its NUL escaped.
  const nlohmann::json p = problem(c, "/v1/runs", body, 422);
  const std::string detail = p.value("detail", "");
  EXPECT_EQ(p["field"], key) << p.dump();
  EXPECT_EQ(detail.find('\0'), std::string::npos) << p.dump();
  EXPECT_EQ(detail.rfind("\\u000000000000000000000u00e9: is not a known run parameter", 0), 0u) << p.dump();
  problem(c, "/v1/sweeps", body, 422);
  // Other control characters and a key that is nothing but a NUL.
  const nlohmann::json tab = problem(c, "/v1/runs", R"({"phi": 0.7, "\u0001\t\u001f": 1})", 422);
  EXPECT_NE(tab.value("detail", "").find("\\u0001\t\\u001f: is not a known run parameter"), std::string::npos)
      << tab.dump();
  problem(c, "/v1/runs", R"({"\u0000": 1})", 422);
  const nlohmann::json study = problem(c, "/v1/studies", R"({"\u0000x": 1})", 422);
  EXPECT_EQ(study["field"], std::string(1, '\0') + "x") << study.dump();
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 0u) << "nothing was stored";
  EXPECT_TRUE(d.alive());
}

TEST(FieldNames, TheSeedIsAnIntegerUpTo2To53Exactly) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto run = tiny_run();
  for (const char* seed : {"9007199254740993", "18446744073709551615", "-1"}) {
    SCOPED_TRACE(seed);
    std::string body = run.dump();
    body.replace(body.find("\"seed\":1"), 8, std::string("\"seed\":") + seed);
    const nlohmann::json p = problem(c, "/v1/runs", body, 422);
    EXPECT_EQ(p["field"], "seed") << p.dump();
    EXPECT_EQ(p["allowed"], "integer [0, 2^53]") << p.dump();
    EXPECT_NE(p.value("detail", "").find(seed), std::string::npos) << p.dump();
  }
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 0u) << "nothing was stored";
  run["seed"] = 9007199254740992ull;  // 2^53, the largest seed
  const Response ok = c.post_json("/v1/runs", run);
  ASSERT_EQ(ok.status, 202) << ok.body;
  EXPECT_EQ(ok.json()["params"]["seed"].get<std::uint64_t>(), 9007199254740992ull);
}

// The "did you mean" of wgclient's unknown options (wetgran/support/edit_distance.h), in the same words.
TEST(FieldNames, AMisspeltFieldGetsTheSuggestionOfTheCommandLine) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  nlohmann::json run = tiny_run();
  run["strian"] = 2;
  const nlohmann::json p = problem(c, "/v1/runs", run.dump(), 422);
  EXPECT_EQ(p["field"], "strian") << p.dump();
  EXPECT_NE(p.value("detail", "").find("unknown field strian; did you mean strain?"), std::string::npos) << p.dump();
  const nlohmann::json sweep = problem(
      c, "/v1/sweeps", R"({"phi": 0.7, "eps": 0.05, "shear_rate": 0.1, "L": 8, "snapshot": 5})", 422);
  EXPECT_NE(sweep.value("detail", "").find("unknown field snapshot; did you mean snapshots?"), std::string::npos)
      << sweep.dump();
  // Nothing near: the plain refusal.
  run.erase("strian");
  run["frobnicate"] = 1;
  EXPECT_NE(problem(c, "/v1/runs", run.dump(), 422).value("detail", "").find("is not a known run parameter"),
            std::string::npos);
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 0u) << "nothing was stored";
}
