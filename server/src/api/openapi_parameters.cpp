// The OpenAPI document's parameter sections, generated from the parameter tables, so that the schema
// cannot disagree with what the daemon accepts.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "api/openapi.h"
#include "api/run_filter_query.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/sweep_grid.h"

namespace wetgran::server {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxGridValues = 1000;  // the sweep's list bound (api_sweeps.cpp)

// The names of the parameters of every protocol that `keep` selects.
template <class Keep>
json common_names(Keep keep) {
  json names = json::array();
  for (const auto& p : run_parameters())
    if (p.protocol.empty() && keep(p)) names.push_back(p.name);
  return names;
}

// For each protocol: if the object is of that protocol (its "protocol" value; absent, the default), the
// names of that protocol's own parameters that `keep` selects are required.
template <class Keep>
json per_protocol_required(Keep keep) {
  const Parameter& protocol = run_parameter("protocol");
  json all = json::array();
  for (const auto& word : protocol.words) {
    json names = json::array();
    for (const auto& p : run_parameters())
      if (!p.protocol.empty() && belongs_to(p, protocol_from_string(word)) && keep(p)) names.push_back(p.name);
    json is = {{"properties", {{"protocol", {{"const", word}}}}}};
    if (protocol.default_value != word) is["required"] = {"protocol"};
    all.push_back({{"if", is}, {"then", {{"required", names}}}});
  }
  return all;
}

const auto kRequired = [](const Parameter& p) { return p.required(); };
// The parameters every params echo holds: one left out at its default (omit_at_default) is not required.
const auto kEchoed = [](const Parameter& p) { return !p.omit_at_default; };

// A grid field of a sweep: one value or a list of them.
json grid_schema(const Parameter& p) {
  json one = p.json_schema();
  json item = one;
  item.erase("description");
  item.erase("default");
  json list = {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxGridValues}, {"items", item}};
  json s = {{"oneOf", json::array({item, list})}, {"description", one["description"]}};
  if (one.contains("default")) s["default"] = one["default"];
  return s;
}

// The query parameters of `op` named in `names`, from `table`. `filters`: parameters that select (absent:
// every value), so their schemas have no default.
void fill_query_parameters(json& op, const std::vector<Parameter>& table, const std::vector<std::string>& names,
                           bool filters = false) {
  if (!op.contains("parameters")) return;
  for (auto& q : op["parameters"]) {
    const std::string name = q.value("name", "");
    if (q.value("in", "") != "query" || std::find(names.begin(), names.end(), name) == names.end()) continue;
    const Parameter* p = find_parameter(table, name);
    if (!p) continue;
    json s = p->json_schema();
    const std::string meaning = s["description"].get<std::string>();
    s.erase("description");
    if (filters) s.erase("default");
    q["schema"] = s;
    const std::string route_note = q.value("description", "");
    q["description"] = route_note.empty() ? meaning : meaning + "; " + route_note;
  }
}

// Appends to `op` the query parameters among `names` it does not list yet: the run filters the route's handler
// reads (run_filter_query.h); schemas and meanings of run parameters come from fill_query_parameters.
void add_filter_parameters(json& op, const std::vector<std::string>& names) {
  std::vector<std::string> listed;
  for (const auto& q : op["parameters"]) listed.push_back(q.value("name", ""));
  for (const auto& name : names) {
    if (std::find(listed.begin(), listed.end(), name) != listed.end()) continue;
    json q = {{"name", name}, {"in", "query"}, {"required", false}};
    if (name == "sweep") q["description"] = "only runs of this sweep";
    if (name == "study") q["description"] = "only runs of this study";
    if (name == "sweep" || name == "study") q["schema"] = {{"type", "string"}};
    op["parameters"].push_back(std::move(q));
  }
}

json generate() {
  json d = json::parse(openapi_text());
  auto& schemas = d["components"]["schemas"];
  for (const auto& p : run_parameters()) {
    schemas["RunParams"]["properties"][p.name] = p.json_schema();
    schemas["RunSubmission"]["properties"][p.name] = p.json_schema();
  }
  schemas["RunParams"]["required"] = common_names(kEchoed);
  schemas["RunParams"]["allOf"] = per_protocol_required(kEchoed);
  schemas["RunSubmission"]["required"] = common_names(kRequired);
  schemas["RunSubmission"]["allOf"] = per_protocol_required(kRequired);
  for (const auto& grid : sweep_grid_parameters_all())
    schemas["SweepRequest"]["properties"][grid] = grid_schema(run_parameter(grid));
  schemas["SweepRequest"]["properties"]["protocol"] = run_parameter("protocol").json_schema();
  for (const char* request : {"RunSubmission", "SweepRequest"})
    schemas[request]["properties"][kPresetParameter] = preset_json_schema();
  schemas["SweepRequest"]["required"] = common_names(kRequired);
  schemas["SweepRequest"]["allOf"] = per_protocol_required(kRequired);
  auto& defaults = d["paths"]["/v1/defaults"]["get"]["responses"]["200"]["content"]["application/json"]["schema"];
  defaults["required"].push_back("presets");
  defaults["properties"]["presets"] = {
      {"type", "array"},
      {"description", "the protocol presets (docs/result-format.md, Presets); an alias with its target's values"},
      {"items",
       {{"type", "object"},
        {"required", {"name", "meaning", "alias_of", "protocol", "sets"}},
        {"properties",
         {{"name", {{"type", "string"}}},
          {"meaning", {{"type", "string"}}},
          {"alias_of", {{"type", {"string", "null"}}}},
          {"protocol", {{"type", "string"}}},
          {"sets", {{"type", "object"}, {"description", "run parameter -> {formula, factor, times_L}"}}}}}}}};
  const std::vector<std::string> filters = run_filter_names(), selection = run_selection_names();
  const auto filled = [&](const char* path, const std::vector<std::string>& names) -> json& {
    json& op = d["paths"][path]["get"];
    add_filter_parameters(op, names);
    fill_query_parameters(op, run_parameters(), names, true);
    return op;
  };
  filled("/v1/runs", filters);
  for (const char* path : {"/v1/fits", "/v1/shear-bands"}) {
    fill_query_parameters(d["paths"][path]["get"], run_parameters(), {"phi", "eps", "L"});
    fill_query_parameters(filled(path, selection), analysis_options(), analysis_option_names());
  }
  fill_query_parameters(filled("/v1/export", filters), analysis_options(), analysis_option_names());
  fill_query_parameters(d["paths"]["/v1/critical-forces"]["get"], run_parameters(), {"phi", "eps", "L"}, true);
  filled("/v1/critical-forces", selection);
  fill_query_parameters(d["paths"]["/v1/universality"]["get"], run_parameters(), {"L"}, true);
  filled("/v1/universality", selection);
  fill_query_parameters(d["paths"]["/v1/stress-flow"]["get"], run_parameters(), {"phi", "eps", "L"}, true);
  filled("/v1/stress-flow", selection);
  return d;
}

}  // namespace

const std::string& openapi_document() {
  static const std::string text = generate().dump(1);
  return text;
}

}  // namespace wetgran::server
