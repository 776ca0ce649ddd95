// The parameter tables against every consumer the daemon has: what POST /v1/runs refuses and the range
// its error names, the query ranges of /v1/runs, /v1/fits and /v1/shear-bands, GET /v1/defaults and the
// served OpenAPI schema. A range written anywhere else than the table would differ from it here.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "api/openapi.h"
#include "test_support.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/defaults_document.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/sweep_grid.h"

using namespace wgtest;
using wetgran::FieldRange;
using wetgran::Parameter;
using wetgran::ParameterType;

namespace {

// Values just outside each end of a range (an open end: the end itself).
std::vector<double> outside(const FieldRange& r) {
  const double step = std::max(1e-6, 1e-6 * (r.hi - r.lo));
  return {r.lo_open ? r.lo : r.lo - step, r.hi_open ? r.hi : r.hi + step};
}

std::vector<double> inside(const FieldRange& r) {
  return {r.lo_open ? std::nextafter(r.lo, r.hi) : r.lo, r.hi_open ? std::nextafter(r.hi, r.lo) : r.hi};
}

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const nlohmann::json kPoint = {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 8},
                               {"strain", 1}, {"strain_skip", 0.5}, {"snapshots", 3}};
const nlohmann::json kCosinePoint = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"force_amplitude", 0.01},
                                     {"L", 8}, {"time", 1}, {"time_skip", 0.5}, {"snapshots", 3}};

const nlohmann::json kStressPoint = {{"protocol", "stress"}, {"phi", 0.7}, {"eps", 0.05}, {"stress", 0.1},
                                     {"L", 8}, {"time", 1}, {"time_skip", 0.5}, {"snapshots", 3}};

// A valid submission of a protocol the parameter belongs to.
const nlohmann::json& point_for(const Parameter& p) {
  if (belongs_to(p, wetgran::Protocol::Shear)) return kPoint;
  return belongs_to(p, wetgran::Protocol::Cosine) ? kCosinePoint : kStressPoint;
}

}  // namespace

TEST(ParameterTable, SubmissionRefusesOutsideEveryRangeNamingTheTablesRange) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  int checked = 0;
  for (const Parameter& p : wetgran::run_parameters()) {
    if (p.type != ParameterType::Number && p.type != ParameterType::Integer) continue;
    for (double v : outside(p.range)) {
      if ((p.name == "strain_skip" || p.name == "time_skip") && v > 1) continue;  // its top is strain's / time's
      nlohmann::json body = point_for(p);
      body[p.name] = p.type == ParameterType::Integer ? nlohmann::json(static_cast<long long>(std::floor(v)))
                                                     : nlohmann::json(v);
      if (p.type == ParameterType::Integer && p.range.contains(std::floor(v))) continue;
      auto r = c.post_json("/v1/runs", body);
      ASSERT_EQ(r.status, 422) << p.name << " = " << text(v) << ": " << r.body;
      EXPECT_EQ(r.json()["field"], p.name) << r.body;
      EXPECT_EQ(r.json()["allowed"], p.allowed()) << r.body;
      ++checked;
    }
  }
  EXPECT_GE(checked, 33);
  // The required parameters of each protocol, one at a time.
  for (const Parameter& p : wetgran::run_parameters()) {
    if (!p.required()) continue;
    nlohmann::json body = point_for(p);
    body.erase(p.name);
    auto r = c.post_json("/v1/runs", body);
    ASSERT_EQ(r.status, 422) << p.name << ": " << r.body;
    EXPECT_EQ(r.json()["field"], p.name) << r.body;
  }
  auto r = c.post_json("/v1/runs", nlohmann::json::object());
  EXPECT_EQ(r.status, 422) << "an empty submission no longer runs a silent default point: " << r.body;
  r = c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}});
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(r.json()["field"], "shear_rate") << r.body;
  // A parameter of the other protocol is refused by name, and a cosine run is not sheared.
  nlohmann::json body = kPoint;
  body["time"] = 5;
  r = c.post_json("/v1/runs", body);
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "time") << r.body;
  body = kCosinePoint;
  body["shear_rate"] = 0.1;
  r = c.post_json("/v1/runs", body);
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "shear_rate") << r.body;
}

TEST(ParameterTable, QueryRangesAreTheTables) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  for (const char* name : {"phi", "eps", "L", "shear_rate"}) {
    const Parameter& p = wetgran::run_parameter(name);
    for (double v : outside(p.range)) {
      auto r = c.get(std::string("/v1/runs?") + name + "=" + text(v));
      EXPECT_EQ(r.status, 422) << name << " = " << text(v) << ": " << r.body;
      EXPECT_EQ(r.json()["allowed"], p.allowed()) << r.body;
    }
    for (double v : inside(p.range)) {
      auto r = c.get(std::string("/v1/runs?") + name + "=" + text(v));
      EXPECT_EQ(r.status, 200) << name << " = " << text(v) << ": " << r.body;
    }
  }
  const Parameter& threshold = wetgran::analysis_option("threshold");
  for (const char* route : {"/v1/fits", "/v1/shear-bands"}) {
    for (double v : outside(wetgran::run_parameter("L").range)) {
      auto r = c.get(std::string(route) + "?eps=0.05&L=" + text(v));
      EXPECT_EQ(r.status, 422) << route << " L = " << text(v) << ": " << r.body;
    }
    for (double v : outside(threshold.range)) {
      auto r = c.get(std::string(route) + "?eps=0.05&L=20&threshold=" + text(v));
      EXPECT_EQ(r.status, 422) << route << " threshold = " << text(v) << ": " << r.body;
      EXPECT_EQ(r.json()["allowed"], threshold.allowed()) << r.body;
    }
    auto r = c.get(std::string(route) + "?eps=0.05&L=20&filter=median");
    EXPECT_EQ(r.status, 422) << r.body;
    EXPECT_EQ(r.json()["allowed"], wetgran::analysis_option("filter").allowed()) << r.body;
  }
}

TEST(ParameterTable, DefaultsDocumentAndOpenApiSchemaAreTheTables) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  auto r = c.get("/v1/defaults");
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json defaults = r.json();
  EXPECT_EQ(defaults, wetgran::defaults_document());
  const auto& analysis = defaults["analysis_options"];
  ASSERT_FALSE(analysis.empty());
  EXPECT_EQ(analysis[0]["name"], "filter");
  EXPECT_EQ(analysis[0]["default"], "amplitude");

  r = c.get("/v1/openapi.json");
  ASSERT_EQ(r.status, 200);
  const auto doc = r.json();
  EXPECT_EQ(doc.dump(), nlohmann::json::parse(wetgran::server::openapi_document()).dump());
  const auto& schemas = doc["components"]["schemas"];
  for (const Parameter& p : wetgran::run_parameters()) {
    EXPECT_EQ(schemas["RunSubmission"]["properties"][p.name], p.json_schema()) << p.name;
    EXPECT_EQ(schemas["RunParams"]["properties"][p.name], p.json_schema()) << p.name;
  }
  for (const auto& grid : wetgran::sweep_grid_parameters_all())
    EXPECT_TRUE(schemas["SweepRequest"]["properties"].contains(grid)) << grid;
  // What a schema requires of an object of protocol `word`: its `required` and that of the allOf branch
  // whose condition names the word (the default protocol's branch also holds when protocol is absent).
  const auto required_of = [](const nlohmann::json& schema, const std::string& word) {
    std::set<std::string> out;
    for (const auto& n : schema["required"]) out.insert(n);
    for (const auto& branch : schema["allOf"])
      if (branch["if"]["properties"]["protocol"]["const"] == word)
        for (const auto& n : branch["then"]["required"]) out.insert(n);
    return out;
  };
  const Parameter& protocol = wetgran::run_parameter("protocol");
  for (const auto& word : protocol.words) {
    std::set<std::string> required, echoed;  // echoed: every parameter a params echo holds
    for (const Parameter& p : wetgran::run_parameters()) {
      if (!wetgran::belongs_to(p, wetgran::protocol_from_string(word))) continue;
      if (!p.omit_at_default) echoed.insert(p.name);  // one left out at its default is not always there
      if (p.required()) required.insert(p.name);
    }
    EXPECT_EQ(required_of(schemas["RunSubmission"], word), required) << word;
    EXPECT_EQ(required_of(schemas["SweepRequest"], word), required) << word;
    EXPECT_EQ(required_of(schemas["RunParams"], word), echoed) << word;
    EXPECT_FALSE(echoed.count("fine_stripes")) << word;  // the echo leaves it out at 0
    EXPECT_TRUE(schemas["RunParams"]["properties"].contains("fine_stripes")) << word;
  }
  for (const auto& branch : schemas["RunSubmission"]["allOf"]) {
    const bool is_default = branch["if"]["properties"]["protocol"]["const"] == protocol.default_value;
    EXPECT_EQ(branch["if"].contains("required"), !is_default) << branch;  // absent protocol: the default's branch
  }
  for (const char* path : {"/v1/fits", "/v1/shear-bands"})
    for (const auto& q : doc["paths"][path]["get"]["parameters"]) {
      const Parameter* p = wetgran::find_parameter(wetgran::analysis_options(), q["name"]);
      if (!p) continue;
      nlohmann::json s = p->json_schema();
      s.erase("description");
      EXPECT_EQ(q["schema"], s) << path << " " << p->name;
    }
}
