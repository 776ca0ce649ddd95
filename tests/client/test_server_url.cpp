// --server URLs (server_url.h) and query strings (api.h).
#include <gtest/gtest.h>

#include "api.h"
#include "errors.h"
#include "server_url.h"

using namespace wgclient;

TEST(ServerUrl, DefaultAndVariants) {
  const auto u = parse_server_url("http://127.0.0.1:8080");
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, "8080");
  EXPECT_EQ(u.prefix, "");
  EXPECT_EQ(u.text, "http://127.0.0.1:8080");
  EXPECT_EQ(parse_server_url("localhost:9000/").port, "9000");
  EXPECT_EQ(parse_server_url("http://example.org").port, "80");
  EXPECT_EQ(parse_server_url("http://example.org").authority(), "example.org");
  EXPECT_EQ(parse_server_url("http://h:1/wetgran/").prefix, "/wetgran");
  const auto v6 = parse_server_url("http://[::1]:8080");
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.authority(), "[::1]:8080");
}

TEST(ServerUrl, Rejected) {
  for (const char* bad : {"https://h:1", "ftp://h", "http://:80", "http://h:0", "http://h:99999", "http://h:x",
                          "http://u@h:1", "http://h:1/?q", "http://[::1"})
    EXPECT_THROW(parse_server_url(bad), UsageError) << bad;
}

TEST(Query, EncodesAndKeepsExactNumbers) {
  Query q;
  q.add("phi", 0.78).add("state", "a b&c").add_if("x", std::optional<double>());
  EXPECT_EQ(q.to_string(), "?phi=0.78&state=a%20b%26c");
  EXPECT_EQ(Query().to_string(), "");
}

TEST(Ids, RunIdsAreSixteenHexDigits) {
  EXPECT_TRUE(is_run_id("cd9ec065e0ddc84a"));
  EXPECT_FALSE(is_run_id("s1"));
  EXPECT_FALSE(is_run_id("CD9EC065E0DDC84A"));
  EXPECT_FALSE(is_run_id("cd9ec065e0ddc84"));
}
