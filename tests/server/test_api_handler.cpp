// The socket-free request handler, in-process: routes match the OpenAPI document one to one, and
// requests run through Api::handle without any I/O.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <cctype>

#include "api/api.h"
#include "exec/local_executor.h"
#include "api/openapi.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "http/problem.h"
#include "test_support.h"
#include "http/url.h"

using namespace wgtest;
using namespace wetgran::server;

namespace {

struct Fixture {
  TempDir dir;
  Store store{dir.file("h.db")};
  RunQueue queue{store};
  LocalExecutor executor{0, LocalOptions{}, queue};
  Api api{store, queue, ApiOptions{}};
  Fixture() { queue.attach(executor); }
  HttpResponse call(std::string method, std::string target, std::string body = {}) {
    HttpRequest r;
    r.method = std::move(method);
    r.target = std::move(target);
    r.body = std::move(body);
    if (!r.body.empty()) r.headers.emplace_back("content-type", "application/json");
    return api.handle(r);
  }
};

}  // namespace

TEST(ApiHandler, RoutesAndOpenApiPathsMatchOneToOne) {
  Fixture f;
  auto doc = nlohmann::json::parse(openapi_text());
  std::set<std::pair<std::string, std::string>> routes, documented;
  for (auto [m, p] : f.api.router().routes()) {
    std::transform(m.begin(), m.end(), m.begin(), [](unsigned char c) { return std::tolower(c); });
    routes.insert({m, p});
  }
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items())
      if (method != "parameters") documented.insert({method, path});
  EXPECT_EQ(routes, documented);
}

TEST(ApiHandler, SubmitGetCancelWithoutSockets) {
  Fixture f;
  auto r = f.call("POST", "/v1/runs", tiny_run().dump());
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = nlohmann::json::parse(r.body)["id"].get<std::string>();
  EXPECT_EQ(f.call("GET", "/v1/runs/" + id).status, 200);
  EXPECT_EQ(f.call("POST", "/v1/runs", tiny_run().dump()).status, 200);
  EXPECT_EQ(f.call("DELETE", "/v1/runs/" + id).status, 200);
  EXPECT_EQ(f.call("DELETE", "/v1/runs/" + id).status, 409);
  auto h = f.call("GET", "/v1/health");
  EXPECT_EQ(nlohmann::json::parse(h.body)["runs"]["cancelled"], 1);
}

TEST(ApiHandler, TargetParsing) {
  auto t = parse_target("/v1/runs/ab%2Fcd?phi=0.7&x=a+b&empty=");
  EXPECT_EQ(t.segments, (std::vector<std::string>{"v1", "runs", "ab/cd"}));
  ASSERT_EQ(t.query.size(), 3u);
  EXPECT_EQ(t.query[1].second, "a b");
  EXPECT_EQ(t.query[2].second, "");
  EXPECT_THROW(parse_target("http://x/"), ApiError);
  EXPECT_THROW(parse_target("/a%0"), ApiError);
}
