#include "wetgran/run_spec.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run_limits.h"
#include "wetgran/support/fnv1a.h"

namespace wetgran {

RunSpec::RunSpec() {
  for (const auto& p : run_parameter_table()) p.set(*this, p.info.required() ? p.info.example : p.info.default_value);
}

void RunSpec::validate() const {
  for (const auto& p : run_parameter_table()) p.info.read(p.get(*this));
  if (!(strain_skip < strain)) {
    char got[64];
    std::snprintf(got, sizeof got, "%.17g", strain_skip);
    throw ValidationError("strain_skip", std::string("value ") + got + " is out of range", run_parameter("strain_skip").allowed());
  }
  validate_derived(*this);
}

RunSpec run_spec_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw ValidationError("(body)", "must be a JSON object", "an object of run parameters (GET /v1/defaults)");
  for (const auto& [key, _] : j.items()) {
    if (!find_parameter(run_parameters(), key))
      throw ValidationError(key, "is not a known run parameter", "the names in GET /v1/defaults or docs/result-format.md");
  }
  RunSpec s;
  for (const auto& p : run_parameter_table()) p.set(s, p.info.take(j));
  s.validate();
  return s;
}

nlohmann::json to_json(const RunSpec& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : run_parameter_table()) j[p.info.name] = p.get(s);
  return j;
}

std::string canonical_string(const RunSpec& s) {
  nlohmann::json j = to_json(s);  // nlohmann::json objects keep keys sorted; doubles print round-trip exact
  j["engine_version"] = kEngineVersion;
  return j.dump();
}

std::string spec_hash(const RunSpec& s) { return support::fnv1a_hex(canonical_string(s)); }

}  // namespace wetgran
