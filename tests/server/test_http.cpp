// HTTP behaviour of the daemon: static files without traversal, bearer token on mutating requests,
// keep-alive, HEAD, Expect: 100-continue, and the OpenAPI document.
#include <gtest/gtest.h>

#include <fstream>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "test_support.h"

using namespace wgtest;
namespace beast = boost::beast;
namespace http = beast::http;

TEST(Http, StaticFilesFromWebRootWithoutTraversal) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "web" / "js");
  std::ofstream(dir.path() / "web" / "index.html") << "<!doctype html><title>wetgran</title>";
  std::ofstream(dir.path() / "web" / "js" / "app.js") << "console.log(1);";
  std::ofstream(dir.path() / "secret.txt") << "TOP-SECRET-CONTENT";
  std::filesystem::create_symlink(dir.path() / "secret.txt", dir.path() / "web" / "link.txt");
  Daemon d(dir, {"--workers", "0", "--web-root", (dir.path() / "web").string()});
  d.start();
  auto c = d.client();
  auto index = c.get("/");
  ASSERT_EQ(index.status, 200);
  EXPECT_NE(index.body.find("wetgran"), std::string::npos);
  EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
  auto js = c.get("/js/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.header("content-type"), "text/javascript; charset=utf-8");
  for (const std::string bad : {"/../secret.txt", "/%2e%2e/secret.txt", "/js/..%2f..%2fsecret.txt", "/link.txt",
                                "/js/%2e%2e/%2e%2e/secret.txt", "/nothere.html", "/js/..\\..\\secret.txt"}) {
    auto r = c.get(bad);
    EXPECT_EQ(r.status, 404) << bad;
    EXPECT_EQ(r.body.find("TOP-SECRET"), std::string::npos) << bad;
  }
  auto head = c.request("HEAD", "/js/app.js");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.header("content-length"), "15");
}

TEST(Http, BearerTokenGuardsMutationsOnly) {
  TempDir dir;
  std::ofstream(dir.file("token")) << "s3cret-token\n";
  Daemon d(dir, {"--workers", "0", "--token-file", dir.file("token")});
  d.start();
  auto c = d.client();
  auto no = c.post_json("/v1/runs", tiny_run());
  EXPECT_EQ(no.status, 401);
  EXPECT_EQ(no.json()["field"], "Authorization");
  EXPECT_NE(no.header("www-authenticate").find("Bearer"), std::string::npos);
  EXPECT_EQ(c.post_json("/v1/runs", tiny_run(), {{"Authorization", "Bearer wrong"}}).status, 401);
  auto yes = c.post_json("/v1/runs", tiny_run(), {{"Authorization", "Bearer s3cret-token"}});
  EXPECT_EQ(yes.status, 202);
  const std::string id = yes.json()["id"];
  EXPECT_EQ(c.del("/v1/runs/" + id).status, 401);
  EXPECT_EQ(c.get("/v1/runs/" + id).status, 200);  // reads stay open
  EXPECT_EQ(c.get("/v1/health").status, 200);
  EXPECT_EQ(c.del("/v1/runs/" + id, {{"Authorization", "Bearer s3cret-token"}}).status, 200);
}

TEST(Http, KeepAliveServesManyRequestsOnOneConnection) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  boost::asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.expires_after(std::chrono::seconds(10));
  stream.connect({boost::asio::ip::make_address("127.0.0.1"), d.port()});
  beast::flat_buffer buf;
  for (int i = 0; i < 5; ++i) {
    http::request<http::string_body> req{http::verb::get, "/v1/health", 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(stream, req);
    http::response<http::string_body> res;
    http::read(stream, buf, res);
    EXPECT_EQ(res.result_int(), 200u);
    EXPECT_TRUE(res.keep_alive());
  }
  // Expect: 100-continue gets an interim response before the body is sent.
  http::request<http::string_body> req{http::verb::post, "/v1/runs", 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::content_type, "application/json");
  req.set(http::field::expect, "100-continue");
  req.body() = tiny_run().dump();
  req.prepare_payload();
  http::request_serializer<http::string_body> sr{req};
  http::write_header(stream, sr);
  http::response<http::empty_body> interim;
  http::read(stream, buf, interim);
  EXPECT_EQ(interim.result(), http::status::continue_);
  http::write(stream, sr);
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  EXPECT_EQ(res.result_int(), 202u) << res.body();
}

TEST(Http, OpenApiDocumentDescribesEveryEndpoint) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto r = d.client().get("/v1/openapi.json");
  ASSERT_EQ(r.status, 200);
  auto doc = r.json();
  EXPECT_EQ(doc["openapi"], "3.1.0");
  const std::vector<std::pair<std::string, std::string>> endpoints = {
      {"post", "/v1/runs"},          {"get", "/v1/runs"},          {"get", "/v1/runs/{id}"},
      {"delete", "/v1/runs/{id}"},   {"get", "/v1/runs/{id}/result"}, {"get", "/v1/runs/{id}/frame"},
      {"get", "/v1/runs/{id}/acceptance"},
      {"post", "/v1/runs/{id}/retry"}, {"post", "/v1/sweeps"},       {"get", "/v1/sweeps"},
      {"get", "/v1/sweeps/{id}"},    {"get", "/v1/fits"},          {"get", "/v1/shear-bands"},
      {"get", "/v1/health"},         {"get", "/v1/openapi.json"}};
  for (const auto& [m, p] : endpoints) EXPECT_TRUE(doc["paths"].contains(p) && doc["paths"][p].contains(m)) << m << " " << p;
}
