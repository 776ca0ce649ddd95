#include "wetgran/analysis/cosine_digest.h"

#include <nlohmann/json.hpp>

#include "analysis/json_out.h"
#include "analysis/json_read.h"

namespace wetgran::analysis {

namespace jr = json_read;
using json_out::num;
using nlohmann::json;

namespace {

inline constexpr int kCosineDigestVersion = 1;
inline constexpr char kCosineDigestKind[] = "cosine_digest";
inline constexpr char kNoForceStart[] = "none";  // params.force_start of a run without a ramp

// params.force_start: a number, or "none" / null / absent when the run has no ramp (NaN).
double read_force_start(const json& params) {
  if (!params.contains("force_start")) return CosineDigest::kNaN;
  const json& v = params["force_start"];
  if (v.is_null() || (v.is_string() && v.get<std::string>() == kNoForceStart)) return CosineDigest::kNaN;
  if (!v.is_number())
    throw ValidationError("params.force_start", "must be a number or \"none\", got " + v.dump(),
                          "a number or \"none\"");
  return v.get<double>();
}

// summary.arrest: {arrested, time, force}; time and force are numbers when arrested (null otherwise).
void read_arrest(const json& summary, CosineDigest& d) {
  const json& arrest = jr::object(summary, "arrest", "summary");
  const std::string path = "summary.arrest";
  d.arrested = jr::boolean(arrest, "arrested", path);
  if (!d.arrested) return;
  d.arrest_time = jr::number(arrest, "time", path);
  d.arrest_force = jr::number(arrest, "force", path);
  if (!(d.arrest_time >= 0))
    throw ValidationError(jr::join(path, "time"), "must be >= 0, got " + arrest["time"].dump(), "[0, time]");
}

}  // namespace

bool is_cosine_result(const json& result) {
  if (!result.is_object() || !result.contains("params") || !result["params"].is_object()) return false;
  const json& params = result["params"];
  return params.contains("protocol") && params["protocol"].is_string() &&
         params["protocol"].get<std::string>() == kCosineProtocol;
}

bool CosineDigest::decreasing_ramp() const {
  return ramp_time > 0 && force_start > force_amplitude && time - ramp_time < ramp_time;
}

double CosineDigest::ramp_rate() const { return (force_start - force_amplitude) / ramp_time; }

CosineDigest cosine_digest_from_result(const json& result, std::string id) {
  CosineDigest d;
  d.id = std::move(id);
  d.status = jr::string(result, "status", "");
  if (result.contains("error") && result["error"].is_string()) d.error = result["error"].get<std::string>();

  const auto& params = jr::object(result, "params", "");
  if (jr::string(params, "protocol", "params") != kCosineProtocol)
    throw ValidationError("params.protocol",
                          "must be \"cosine\" for the critical-force analysis, got " + params["protocol"].dump() +
                              " (shear runs are fitted by wgsim fit)",
                          "\"cosine\"");
  d.phi = jr::number(params, "phi", "params");
  d.eps = jr::number(params, "eps", "params");
  d.L = jr::number(params, "L", "params");
  if (!jr::member(params, "seed", "params").is_number_unsigned())
    throw ValidationError("params.seed", "must be a non-negative integer", "");
  d.seed = params["seed"].get<std::uint64_t>();
  d.force_amplitude = jr::number(params, "force_amplitude", "params");
  d.force_start = read_force_start(params);
  d.ramp_time = jr::number(params, "ramp_time", "params");
  d.time = jr::number(params, "time", "params");
  if (d.ramp_time > 0 && !(d.force_start >= 0))
    throw ValidationError("params.force_start", "must be a number when ramp_time > 0 (the force at t = 0 of the ramp)",
                          "[0, 100]");
  if (result.contains("cpu_seconds") && result["cpu_seconds"].is_number())
    d.cpu_seconds = result["cpu_seconds"].get<double>();
  if (!d.ok()) return d;  // counted as failed by the analysis; its summary (if any) is not trusted

  d.N = jr::integer<int>(result, "N", "");
  d.n_a = jr::number(result, "n_a", "");
  d.cpu_seconds = jr::number(result, "cpu_seconds", "");
  const auto& summary = jr::object(result, "summary", "");
  d.V_mean = jr::number(summary, "V_mean", "summary");
  d.nu_flow = jr::number_or_null(summary, "nu_flow", "summary");
  d.rupture_rate = jr::number(summary, "rupture_rate", "summary");
  read_arrest(summary, d);
  return d;
}

json to_json(const CosineDigest& d) {
  json j;
  j["digest_version"] = kCosineDigestVersion;
  j["kind"] = kCosineDigestKind;
  j["id"] = d.id;
  j["status"] = d.status;
  if (!d.error.empty()) j["error"] = d.error;
  j["phi"] = d.phi;
  j["eps"] = d.eps;
  j["L"] = d.L;
  j["seed"] = d.seed;
  j["N"] = d.N;
  j["n_a"] = d.n_a;
  j["cpu_seconds"] = d.cpu_seconds;
  j["force_amplitude"] = d.force_amplitude;
  j["force_start"] = num(d.force_start);
  j["ramp_time"] = d.ramp_time;
  j["time"] = d.time;
  j["V_mean"] = num(d.V_mean);
  j["nu_flow"] = num(d.nu_flow);
  j["rupture_rate"] = num(d.rupture_rate);
  j["arrested"] = d.arrested;
  j["arrest_time"] = num(d.arrest_time);
  j["arrest_force"] = num(d.arrest_force);
  return j;
}

CosineDigest cosine_digest_from_json(const json& j) {
  jr::expect_integer(j, "digest_version", "", kCosineDigestVersion);
  jr::expect_string(j, "kind", "", kCosineDigestKind);
  CosineDigest d;
  d.id = jr::string(j, "id", "");
  d.status = jr::string(j, "status", "");
  if (j.contains("error")) d.error = jr::string(j, "error", "");
  d.phi = jr::number(j, "phi", "");
  d.eps = jr::number(j, "eps", "");
  d.L = jr::number(j, "L", "");
  d.seed = jr::integer<std::uint64_t>(j, "seed", "");
  d.N = jr::integer<int>(j, "N", "");
  d.n_a = jr::number(j, "n_a", "");
  d.cpu_seconds = jr::number(j, "cpu_seconds", "");
  d.force_amplitude = jr::number(j, "force_amplitude", "");
  d.force_start = jr::number_or_null(j, "force_start", "");
  d.ramp_time = jr::number(j, "ramp_time", "");
  d.time = jr::number(j, "time", "");
  d.V_mean = jr::number_or_null(j, "V_mean", "");
  d.nu_flow = jr::number_or_null(j, "nu_flow", "");
  d.rupture_rate = jr::number_or_null(j, "rupture_rate", "");
  d.arrested = jr::boolean(j, "arrested", "");
  d.arrest_time = jr::number_or_null(j, "arrest_time", "");
  d.arrest_force = jr::number_or_null(j, "arrest_force", "");
  return d;
}

}  // namespace wetgran::analysis
