// Bad input: every malformed or out-of-range request gets the right 4xx problem+json naming the field
// and its allowed values, the daemon keeps serving, and the store is unchanged.
#include <gtest/gtest.h>

#include "test_support.h"

using namespace wgtest;

namespace {

struct Case {
  std::string name, method, target;
  std::map<std::string, std::string> headers;
  std::string body;
  int status;
  std::string field;  // expected "field" (empty: not checked)
};

const std::map<std::string, std::string> kJson = {{"Content-Type", "application/json"}};

std::string run_with(const std::string& key, const nlohmann::json& value) {
  auto j = tiny_run();
  j[key] = value;
  return j.dump();
}

// A tiny run with `member` (raw JSON text, e.g. "\"phi\": 1e999") in place of its key `key`.
std::string run_text_with(const std::string& key, const std::string& member) {
  auto j = tiny_run();
  j.erase(key);
  return "{" + member + "," + j.dump().substr(1);
}

std::string sweep_with(const std::string& key, const nlohmann::json& value) {
  nlohmann::json j = {{"phi", {0.7}}, {"eps", {0.05}}, {"shear_rate", {0.1}}, {"L", 8}, {"seeds", 2}};
  if (value.is_null())
    j.erase(key);
  else
    j[key] = value;
  return j.dump();
}

std::string big_grid() {  // 6 x 10000 = 60000 runs, over the 50000 limit
  auto j = nlohmann::json::parse(sweep_with("seeds", 10000));
  j["shear_rate"] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  return j.dump();
}

// Everything a client can see of the store.
std::string snapshot(const Client& c) {
  return c.get("/v1/runs?limit=1000").body + c.get("/v1/sweeps?limit=1000").body +
         c.get("/v1/health").json()["runs"].dump();
}

}  // namespace

TEST(BadRequests, EachAnsweredWithProblemJsonAndStoreUnchanged) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  // Some content to protect: one run and one sweep.
  const std::string queued_id = c.post_json("/v1/runs", tiny_run(42)).json()["id"];
  ASSERT_EQ(c.post_json("/v1/sweeps", nlohmann::json::parse(sweep_with("seeds", 2))).status, 202);
  const std::string before = snapshot(c);
  const std::string unknown = "/v1/runs/0123456789abcdef";

  std::vector<Case> cases = {
      {"malformed JSON", "POST", "/v1/runs", kJson, "{\"phi\": 0.7,", 400, "(body)"},
      {"JSON array body", "POST", "/v1/runs", kJson, "[1, 2]", 400, "(body)"},
      {"empty body", "POST", "/v1/runs", kJson, "", 400, "(body)"},
      {"deeply nested body", "POST", "/v1/runs", kJson, std::string(200, '[') + std::string(200, ']'), 400, "(body)"},
      {"text/plain body", "POST", "/v1/runs", {{"Content-Type", "text/plain"}}, tiny_run().dump(), 415, "Content-Type"},
      {"no content type", "POST", "/v1/sweeps", {}, sweep_with("seeds", 2), 415, "Content-Type"},
      {"phi out of range", "POST", "/v1/runs", kJson, run_with("phi", 2.0), 422, "phi"},
      {"phi not a number", "POST", "/v1/runs", kJson, run_with("phi", "dense"), 422, "phi"},
      {"eps negative", "POST", "/v1/runs", kJson, run_with("eps", -0.1), 422, "eps"},
      {"L too small", "POST", "/v1/runs", kJson, run_with("L", 1), 422, "L"},
      {"seed negative", "POST", "/v1/runs", kJson, run_with("seed", -3), 422, "seed"},
      {"zero snapshots", "POST", "/v1/runs", kJson, run_with("snapshots", 0), 422, "snapshots"},
      {"unknown integrator", "POST", "/v1/runs", kJson, run_with("integrator", "rk4"), 422, "integrator"},
      {"unknown field", "POST", "/v1/runs", kJson, run_with("temperature", 1), 422, "temperature"},
      {"priority not integer", "POST", "/v1/runs", kJson, run_with("priority", "high"), 422, "priority"},
      {"priority out of range", "POST", "/v1/runs", kJson, run_with("priority", 5000), 422, "priority"},
      {"strain_skip beyond strain", "POST", "/v1/runs", kJson, run_with("strain_skip", 5), 422, "strain_skip"},
      {"body too large", "POST", "/v1/runs", kJson, std::string(1100000, ' '), 413, "body"},
      {"unknown run", "GET", unknown, {}, "", 404, "id"},
      {"malformed run id", "GET", "/v1/runs/not-an-id", {}, "", 404, "id"},
      {"run id not UTF-8", "GET", "/v1/runs/%FF%FE", {}, "", 404, "id"},
      {"unknown key not UTF-8", "POST", "/v1/runs", kJson, "{\"\xff\": 1}", 400, "(body)"},
      {"cancel unknown run", "DELETE", unknown, {}, "", 404, "id"},
      {"retry unknown run", "POST", unknown + "/retry", {}, "", 404, "id"},
      {"result of unknown run", "GET", unknown + "/result", {}, "", 404, "id"},
      {"result of queued run", "GET", "/v1/runs/" + queued_id + "/result", {}, "", 409, "state"},
      {"retry of queued run", "POST", "/v1/runs/" + queued_id + "/retry", {}, "", 409, "state"},
      {"unknown sweep", "GET", "/v1/sweeps/s999", {}, "", 404, "id"},
      {"PUT on runs", "PUT", "/v1/runs", kJson, "{}", 405, "method"},
      {"DELETE on health", "DELETE", "/v1/health", {}, "", 405, "method"},
      {"POST on the page", "POST", "/index.html", kJson, "{}", 405, "method"},
      {"unknown endpoint", "GET", "/v1/nothing", {}, "", 404, "path"},
      {"unknown state", "GET", "/v1/runs?state=sleeping", {}, "", 422, "state"},
      {"limit zero", "GET", "/v1/runs?limit=0", {}, "", 422, "limit"},
      {"limit not a number", "GET", "/v1/runs?limit=ten", {}, "", 400, "limit"},
      {"unknown query parameter", "GET", "/v1/runs?ph=0.7", {}, "", 400, "ph"},
      {"repeated query parameter", "GET", "/v1/runs?phi=0.7&phi=0.8", {}, "", 400, "phi"},
      {"malformed cursor", "GET", "/v1/runs?cursor=-5", {}, "", 400, "cursor"},
      {"bad percent escape", "GET", "/v1/runs?phi=%zz", {}, "", 400, "query"},
      {"fit without L", "GET", "/v1/fits?eps=0.05", {}, "", 400, "L"},
      {"fit with unknown filter", "GET", "/v1/fits?eps=0.05&L=8&filter=median", {}, "", 422, "filter"},
      {"fit with bad window", "GET", "/v1/fits?eps=0.05&L=8&window=maybe", {}, "", 400, "window"},
      {"fit with negative threshold", "GET", "/v1/fits?eps=0.05&L=8&threshold=-1", {}, "", 422, "threshold"},
      {"fit of a point without runs", "GET", "/v1/fits?phi=0.5&eps=0.05&L=8", {}, "", 404, "phi"},
      {"shear bands without eps", "GET", "/v1/shear-bands?L=8", {}, "", 400, "eps"},
      {"sweep without eps", "POST", "/v1/sweeps", kJson, sweep_with("eps", nullptr), 422, "eps"},
      {"sweep with a string phi", "POST", "/v1/sweeps", kJson, sweep_with("phi", {0.7, "a"}), 422, "phi[1]"},
      {"sweep with phi out of range", "POST", "/v1/sweeps", kJson, sweep_with("phi", {0.7, 0.95}), 422, "phi[1]"},
      {"sweep with one phi out of range", "POST", "/v1/sweeps", kJson, sweep_with("phi", 0.95), 422, "phi"},
      {"sweep with zero seeds", "POST", "/v1/sweeps", kJson, sweep_with("seeds", 0), 422, "seeds"},
      {"sweep with seed", "POST", "/v1/sweeps", kJson, sweep_with("seed", 1), 422, "seed"},
      {"sweep grid too large", "POST", "/v1/sweeps", kJson, big_grid(), 422, "seeds"},
      {"malformed idempotency key", "POST", "/v1/sweeps", {{"Content-Type", "application/json"}, {"Idempotency-Key", "a b"}}, sweep_with("seeds", 2), 400, "Idempotency-Key"},
      {"path traversal", "GET", "/%2e%2e/%2e%2e/etc/passwd", {}, "", 404, "path"},
      {"phi beyond a double", "POST", "/v1/runs", kJson, run_text_with("phi", "\"phi\": 1e999"), 422, "phi"},
      {"negative phi beyond a double", "POST", "/v1/runs", kJson, run_text_with("phi", "\"phi\": -1e999"), 422, "phi"},
      {"seed of 400 digits", "POST", "/v1/runs", kJson, run_text_with("seed", "\"seed\": 1" + std::string(400, '0')),
       422, "seed"},
      {"sweep list element beyond a double", "POST", "/v1/sweeps", kJson,
       R"({"phi": [0.7, 1e999], "eps": [0.05], "shear_rate": [0.1], "L": 8})", 422, "phi[1]"},
      {"duplicate key", "POST", "/v1/runs", kJson, run_text_with("phi", "\"phi\": 0.7, \"phi\": 0.8"), 400, "phi"},
      {"duplicate key spelt with an escape", "POST", "/v1/runs", kJson,
       run_text_with("phi", "\"phi\": 0.7, \"ph\\u0069\": 0.8"), 400, "phi"},
      {"duplicate key in a sweep", "POST", "/v1/sweeps", kJson,
       R"({"phi": [0.7], "eps": [0.05], "shear_rate": [0.1], "seeds": 2, "seeds": 3})", 400, "seeds"},
      {"unknown parameter on health", "GET", "/v1/health?verbose=1", {}, "", 400, "verbose"},
      {"unknown parameter on openapi", "GET", "/v1/openapi.json?v=3", {}, "", 400, "v"},
      {"unknown parameter on a run", "GET", "/v1/runs/" + queued_id + "?fields=id", {}, "", 400, "fields"},
      {"unknown parameter on a result", "GET", "/v1/runs/" + queued_id + "/result?x=1", {}, "", 400, "x"},
      {"unknown parameter on a frame", "GET", "/v1/runs/" + queued_id + "/frame?x=1", {}, "", 400, "x"},
      {"unknown parameter on a submit", "POST", "/v1/runs?dry_run=1", kJson, tiny_run(43).dump(), 400, "dry_run"},
      {"unknown parameter on a cancel", "DELETE", "/v1/runs/" + queued_id + "?force=1", {}, "", 400, "force"},
      {"unknown parameter on the page", "GET", "/index.html?v=2", {}, "", 400, "v"},
      {"query phi beyond a double", "GET", "/v1/runs?phi=1e999", {}, "", 422, "phi"},
      {"query limit beyond 64 bits", "GET", "/v1/runs?limit=99999999999999999999", {}, "", 422, "limit"},
      {"query cursor beyond 64 bits", "GET", "/v1/sweeps?cursor=99999999999999999999", {}, "", 400, "cursor"},
      {"fit threshold beyond a double", "GET", "/v1/fits?eps=0.05&L=8&threshold=1e999", {}, "", 422, "threshold"},
      {"fit bootstrap below 64 bits", "GET", "/v1/fits?eps=0.05&L=8&bootstrap=-99999999999999999999", {}, "", 422,
       "bootstrap"},
  };
  ASSERT_GE(cases.size(), 20u);
  for (const auto& tc : cases) {
    SCOPED_TRACE(tc.name);
    auto r = c.request(tc.method, tc.target, tc.body, tc.headers);
    EXPECT_EQ(r.status, tc.status) << r.body;
    EXPECT_EQ(r.header("content-type"), "application/problem+json");
    auto p = nlohmann::json::parse(r.body, nullptr, false);
    ASSERT_TRUE(p.is_object()) << r.body;
    for (const char* k : {"type", "title", "status", "detail", "field", "allowed"}) EXPECT_TRUE(p.contains(k)) << k;
    EXPECT_EQ(p["status"], tc.status);
    if (!tc.field.empty()) {
      EXPECT_EQ(p["field"], tc.field) << r.body;
    }
    EXPECT_TRUE(p["allowed"].is_string()) << r.body;
    for (const char* library_text : {"json.exception", "[json.", "nlohmann", "bad method", "bad target"})
      EXPECT_EQ(r.body.find(library_text), std::string::npos) << r.body;
    if (tc.status == 405) {
      EXPECT_FALSE(r.header("allow").empty());
    }
    ASSERT_EQ(c.get("/v1/health").status, 200) << "daemon stopped answering after: " << tc.name;
  }
  // Not even parseable as HTTP: 400 and the connection is closed.
  const std::string raw = c.raw("GARBAGE / NONSENSE\r\n\r\n");
  EXPECT_NE(raw.find(" 400 "), std::string::npos) << raw;
  const std::string raw2 = c.raw("GET /v1/\xff\xfe HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(raw2.find("HTTP/1.1 4"), std::string::npos) << raw2;
  EXPECT_EQ(c.get("/v1/health").status, 200);
  EXPECT_EQ(snapshot(c), before);
  EXPECT_TRUE(d.alive());
  EXPECT_EQ(d.terminate(), 0);
}
