#include "wetgran/run/run_spec.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_limits.h"
#include "wetgran/support/edit_distance.h"
#include "wetgran/support/fnv1a.h"
#include "wetgran/support/number_text.h"

namespace wetgran {
namespace {

using support::exact_number;

// "time, time_skip, force_amplitude, …": the parameters only protocol p has, for error texts.
std::string own_parameters(Protocol p) {
  std::string out;
  for (const auto& q : run_parameters())
    if (!q.protocol.empty() && belongs_to(q, p)) out += (out.empty() ? "" : ", ") + q.name;
  return out;
}

// A ramp's start value is given exactly when the ramp is (ramp_time > 0): `start` names the field.
void validate_ramp_start(const RunSpec& s, const char* start, double value) {
  if (s.ramp_time > 0 && value < 0)
    throw ValidationError(start, "is required when ramp_time > 0 (the value the ramp starts from)",
                          run_parameter(start).range.text());
  if (!(s.ramp_time > 0) && value >= 0)
    throw ValidationError(start, "is used only with a ramp: give ramp_time > 0 too, or leave " + std::string(start) +
                                     " out",
                          "\"none\" when ramp_time is 0");
}

// A timed protocol's spec holds shear_rate 0 (a cosine box is not sheared, a stress run's rate is computed).
[[noreturn]] void refuse_shear_rate(Protocol p) {
  throw ValidationError("shear_rate",
                        std::string("must be 0 or absent for protocol ") + to_string(p) +
                            (p == Protocol::Cosine ? " (the box is not sheared)" : " (the shear rate follows the stress)"),
                        "0");
}

// The checks that tie parameters of one protocol together.
void validate_protocol(const RunSpec& s) {
  const bool timed = timed_protocol(s.protocol);
  const char* length = timed ? "time_skip" : "strain_skip";
  if (!(s.strain_skip < s.strain))
    throw ValidationError(length, "value " + exact_number(s.strain_skip) + " is out of range", run_parameter(length).allowed());
  if (!timed) return;
  if (s.shear_rate != 0) refuse_shear_rate(s.protocol);
  if (s.protocol == Protocol::Stress) return validate_ramp_start(s, "stress_start", s.stress_start);
  if (!(s.eps > 0))
    throw ValidationError("eps", "must be > 0 for protocol cosine: without bridges nothing dissipates the field's work",
                          FieldRange{0, run_parameter("eps").range.hi, true}.text());
  validate_ramp_start(s, "force_start", s.force_start);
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
    if (key == "shear_rate" && timed_protocol(s.protocol) && value.is_number() && value.get<double>() == 0) continue;
    if (key == "shear_rate" && timed_protocol(s.protocol)) refuse_shear_rate(s.protocol);
    throw ValidationError(key, std::string("is not a parameter of protocol ") + to_string(s.protocol),
                          std::string("the parameters of every protocol and ") + own_parameters(s.protocol));
  }
  for (const auto& p : run_parameter_table())
    if (belongs_to(p.info, s.protocol)) p.set(s, p.info.take(j));
  if (timed_protocol(s.protocol)) s.shear_rate = 0;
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
