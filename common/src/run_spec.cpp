#include "wetgran/run_spec.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run_limits.h"
#include "wetgran/support/edit_distance.h"
#include "wetgran/support/fnv1a.h"

namespace wetgran {
namespace {

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// "time, time_skip, force_amplitude, …": the parameters only protocol p has, for error texts.
std::string own_parameters(Protocol p) {
  std::string out;
  for (const auto& q : run_parameters())
    if (!q.protocol.empty() && belongs_to(q, p)) out += (out.empty() ? "" : ", ") + q.name;
  return out;
}

// The checks that tie parameters of one protocol together.
void validate_protocol(const RunSpec& s) {
  const bool cosine = s.protocol == Protocol::Cosine;
  const char* length = cosine ? "time_skip" : "strain_skip";
  if (!(s.strain_skip < s.strain))
    throw ValidationError(length, "value " + exact(s.strain_skip) + " is out of range", run_parameter(length).allowed());
  if (!cosine) return;
  if (s.shear_rate != 0)
    throw ValidationError("shear_rate", "must be 0 or absent for protocol cosine (the box is not sheared)", "0");
  if (!(s.eps > 0))
    throw ValidationError("eps", "must be > 0 for protocol cosine: without bridges nothing dissipates the field's work",
                          FieldRange{0, run_parameter("eps").range.hi, true}.text());
  if (s.ramp_time > 0 && s.force_start < 0)
    throw ValidationError("force_start", "is required when ramp_time > 0 (the force the ramp starts from)",
                          run_parameter("force_start").range.text());
  if (!(s.ramp_time > 0) && s.force_start >= 0)
    throw ValidationError("force_start", "is used only with a ramp: give ramp_time > 0 too, or leave force_start out",
                          "\"none\" when ramp_time is 0");
}

}  // namespace


RunSpec::RunSpec() {
  // The cosine rows first: time and time_skip share their fields with strain and strain_skip, whose
  // defaults (the default protocol's) are set last.
  const auto set_default = [this](const RunParameter& p) {
    p.set(*this, p.info.required() ? p.info.example : p.info.default_value);
  };
  for (const auto& p : run_parameter_table())
    if (!belongs_to(p.info, Protocol::Shear)) set_default(p);
  for (const auto& p : run_parameter_table())
    if (belongs_to(p.info, Protocol::Shear)) set_default(p);
}

void RunSpec::validate() const {
  for (const auto& p : run_parameter_table())
    if (belongs_to(p.info, protocol)) p.info.read(p.get(*this));
  validate_protocol(*this);
  validate_derived(*this);
}

RunSpec run_spec_from_json(const nlohmann::json& request) {
  if (!request.is_object())
    throw ValidationError("(body)", "must be a JSON object", "an object of run parameters (GET /v1/defaults)");
  const nlohmann::json j = expand_preset(request);
  RunSpec s;
  s.protocol = protocol_from_string(run_parameter("protocol").take(j).get<std::string>());
  for (const auto& [key, value] : j.items()) {
    const Parameter* p = find_parameter(run_parameters(), key);
    if (!p) {
      std::vector<std::string> names;
      for (const auto& known : run_parameters()) names.push_back(known.name);
      throw ValidationError(key, unknown_name("field", key, names).value_or("is not a known run parameter"),
                            "the names in GET /v1/defaults or docs/result-format.md");
    }
    if (belongs_to(*p, s.protocol)) continue;
    if (key == "shear_rate" && s.protocol == Protocol::Cosine) {
      if (value.is_number() && value.get<double>() == 0) continue;
      throw ValidationError("shear_rate", "must be 0 or absent for protocol cosine (the box is not sheared)", "0");
    }
    throw ValidationError(key, std::string("is not a parameter of protocol ") + to_string(s.protocol),
                          std::string("the parameters of every protocol and ") + own_parameters(s.protocol));
  }
  for (const auto& p : run_parameter_table())
    if (belongs_to(p.info, s.protocol)) p.set(s, p.info.take(j));
  if (s.protocol == Protocol::Cosine) s.shear_rate = 0;
  s.validate();
  return s;
}

nlohmann::json to_json(const RunSpec& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : run_parameter_table()) {
    if (!belongs_to(p.info, s.protocol)) continue;
    nlohmann::json v = p.get(s);
    if (p.info.omit_at_default && v == p.info.default_value) continue;
    j[p.info.name] = std::move(v);
  }
  return j;
}

std::string canonical_string(const RunSpec& s) {
  nlohmann::json j = to_json(s);  // nlohmann::json objects keep keys sorted; doubles print round-trip exact
  // The thread count changes a run's last bits, so it is part of the identity; a one-thread run's text has
  // no threads key, which keeps the identities of the sequential runs in existing stores.
  if (s.threads == 1) j.erase("threads");
  j["engine_version"] = kEngineVersion;
  return j.dump();
}

std::string spec_hash(const RunSpec& s) { return support::fnv1a_hex(canonical_string(s)); }

}  // namespace wetgran
