#include "wetgran/analysis/cosine_digest.h"

#include <nlohmann/json.hpp>

#include "analysis/json_read.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

namespace jr = json_read;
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

const document::Table<CosineDigest>& document_table(document::Tag<CosineDigest>) {
  using D = CosineDigest;
  using document::field;
  using document::Null;
  const std::string force = units::kForceUnit, time = units::kTimeUnit;
  static const document::Table<D> t{
      "",
      "one cosine run reduced for the critical-force analysis (docs/analysis.md): null numbers are undefined",
      {document::constant<D>("digest_version", kCosineDigestVersion, "version of this document's form"),
       document::constant<D>("kind", kCosineDigestKind, "the document's kind"),
       field("id", &D::id, "", "run id (daemon) or file name (wgsim fit)"),
       field("status", &D::status, "", "the result's status; only ok digests enter the analysis"),
       document::if_present(field("error", &D::error, "", "the result's reason, when not ok"),
                            [](const D& d) { return !d.error.empty(); }),
       field("phi", &D::phi, "", "target packing fraction"),
       field("eps", &D::eps, units::kEnergyUnit, "rupture energy"),
       field("L", &D::L, units::kLengthUnit, "box size"),
       field("seed", &D::seed, "", "the run's seed"),
       field("N", &D::N, "", "disks"),
       field("n_a", &D::n_a, units::kNumberDensityUnit, "number density"),
       field("cpu_seconds", &D::cpu_seconds, units::kCpuTimeUnit, "CPU time of the whole run"),
       field("force_amplitude", &D::force_amplitude, force, "the force from ramp_time on"),
       field("force_start", &D::force_start, force, "the force at t = 0 of a ramp; null: no ramp", Null::Allowed),
       field("ramp_time", &D::ramp_time, time, "length of the ramp; 0: fixed force"),
       field("time", &D::time, time, "the run length"),
       field("V_mean", &D::V_mean, "D/tau", "time-mean flow amplitude", Null::Allowed),
       field("nu_flow", &D::nu_flow, units::kRuptureRateUnit, "ruptures per disk per unit strain; null when V_mean = 0",
             Null::Allowed),
       field("rupture_rate", &D::rupture_rate, "ruptures per tau", "ruptures per unit time", Null::Allowed),
       field("arrested", &D::arrested, "", "whether the flow arrested"),
       field("arrest_time", &D::arrest_time, time, "when it arrested; null when not arrested", Null::Allowed),
       field("arrest_force", &D::arrest_force, force, "the force at arrest_time; null when not arrested",
             Null::Allowed)}};
  return t;
}

json to_json(const CosineDigest& d) { return document::write(d); }

CosineDigest cosine_digest_from_json(const json& j) { return document::read<CosineDigest>(j); }

}  // namespace wetgran::analysis
