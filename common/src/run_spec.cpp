#include "wetgran/run_spec.h"

#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

namespace wetgran {

ValidationError::ValidationError(std::string field, std::string message, std::string allowed)
    : std::runtime_error(field + ": " + message + (allowed.empty() ? "" : " (allowed: " + allowed + ")")),
      field_(std::move(field)),
      allowed_(std::move(allowed)),
      detail_(message) {}

namespace {

void check_range(const char* field, double v, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s%g, %g%s", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
    char got[64];
    std::snprintf(got, sizeof got, "%.17g", v);
    throw ValidationError(field, std::string("value ") + got + " is out of range", buf);
  }
}

// Every accepted key, with a description of its allowed values for type errors.
const std::set<std::string>& known_keys() {
  static const std::set<std::string> keys = {
      "phi",  "eps",        "shear_rate",     "L",           "seed",       "strain",   "strain_skip",
      "snapshots", "C",     "alpha",          "dt",          "dt_factor",  "integrator", "skin",
      "velocity_noise",     "max_overlap",    "energy_tol",  "profiles",   "window",   "frame"};
  return keys;
}

double get_number(const nlohmann::json& j, const char* key, double def, const char* allowed) {
  if (!j.contains(key)) return def;
  const auto& v = j.at(key);
  if (!v.is_number()) throw ValidationError(key, "must be a number, got " + std::string(v.type_name()), allowed);
  return v.get<double>();
}

bool get_bool(const nlohmann::json& j, const char* key, bool def) {
  if (!j.contains(key)) return def;
  const auto& v = j.at(key);
  if (!v.is_boolean()) throw ValidationError(key, "must be a boolean, got " + std::string(v.type_name()), "true, false");
  return v.get<bool>();
}

}  // namespace

void RunSpec::validate() const {
  check_range("phi", phi, 0.05, 0.90, false, false);
  check_range("eps", eps, 0.0, 1.0, false, false);
  check_range("shear_rate", shear_rate, 0.0, 10.0, false, false);
  check_range("L", L, 5.0, 2000.0, false, false);
  check_range("strain", strain, 0.0, 1e6, true, false);
  check_range("strain_skip", strain_skip, 0.0, strain, false, true);
  check_range("snapshots", snapshots, 1, 100000, false, false);
  check_range("C", C, 0.0, 1e12, true, false);
  check_range("alpha", alpha, 0.25, 4.0, false, false);
  if (dt != 0.0) check_range("dt", dt, 0.0, 1.0, true, false);
  check_range("dt_factor", dt_factor, 0.0, 100.0, true, false);
  check_range("skin", skin, 0.01, 2.0, false, false);
  check_range("velocity_noise", velocity_noise, 0.0, 10.0, false, false);
  check_range("max_overlap", max_overlap, 0.0, 1.0, true, false);
  check_range("energy_tol", energy_tol, 0.0, 1e6, true, false);
  if (seed > (std::uint64_t{1} << 53)) throw ValidationError("seed", "is too large", "integer [0, 2^53]");
}

RunSpec run_spec_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw ValidationError("(body)", "must be a JSON object", "object with fields phi, eps, ...");
  for (const auto& [key, _] : j.items()) {
    if (!known_keys().contains(key)) throw ValidationError(key, "is not a known run parameter", "see docs/result-format.md");
  }
  RunSpec s;
  s.phi = get_number(j, "phi", s.phi, "[0.05, 0.9]");
  s.eps = get_number(j, "eps", s.eps, "[0, 1]");
  s.shear_rate = get_number(j, "shear_rate", s.shear_rate, "[0, 10]");
  s.L = get_number(j, "L", s.L, "[5, 2000]");
  if (j.contains("seed")) {
    const auto& v = j.at("seed");
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0))
      throw ValidationError("seed", "must be a non-negative integer", "integer [0, 2^53]");
    s.seed = v.get<std::uint64_t>();
  }
  s.strain = get_number(j, "strain", s.strain, "(0, 1e6]");
  s.strain_skip = get_number(j, "strain_skip", s.strain_skip, "[0, strain)");
  if (j.contains("snapshots")) {
    const auto& v = j.at("snapshots");
    if (!v.is_number_integer()) throw ValidationError("snapshots", "must be an integer", "[1, 100000]");
    const auto n = v.get<std::int64_t>();
    if (n < 1 || n > 100000) throw ValidationError("snapshots", "value " + std::to_string(n) + " is out of range", "[1, 100000]");
    s.snapshots = static_cast<int>(n);
  }
  s.C = get_number(j, "C", s.C, "(0, 1e12]");
  s.alpha = get_number(j, "alpha", s.alpha, "[0.25, 4]");
  if (j.contains("dt")) {
    const auto& v = j.at("dt");
    if (v.is_string() && v.get<std::string>() == "auto") {
      s.dt = 0.0;
    } else if (v.is_number()) {
      s.dt = v.get<double>();
      if (!(s.dt > 0.0)) throw ValidationError("dt", "must be positive or \"auto\"", "\"auto\" or (0, 1]");
    } else {
      throw ValidationError("dt", "must be a number or \"auto\"", "\"auto\" or (0, 1]");
    }
  }
  s.dt_factor = get_number(j, "dt_factor", s.dt_factor, "(0, 100]");
  if (j.contains("integrator")) {
    const auto& v = j.at("integrator");
    const std::string name = v.is_string() ? v.get<std::string>() : "";
    if (name == "gear5") s.integrator = Integrator::Gear5;
    else if (name == "verlet") s.integrator = Integrator::Verlet;
    else throw ValidationError("integrator", "unknown integrator " + v.dump(), "\"gear5\", \"verlet\"");
  }
  s.skin = get_number(j, "skin", s.skin, "[0.01, 2]");
  s.velocity_noise = get_number(j, "velocity_noise", s.velocity_noise, "[0, 10]");
  s.max_overlap = get_number(j, "max_overlap", s.max_overlap, "(0, 1]");
  s.energy_tol = get_number(j, "energy_tol", s.energy_tol, "(0, 1e6]");
  s.profiles = get_bool(j, "profiles", s.profiles);
  s.window = get_bool(j, "window", s.window);
  s.frame = get_bool(j, "frame", s.frame);
  s.validate();
  return s;
}

nlohmann::json to_json(const RunSpec& s) {
  nlohmann::json j;
  j["phi"] = s.phi;
  j["eps"] = s.eps;
  j["shear_rate"] = s.shear_rate;
  j["L"] = s.L;
  j["seed"] = s.seed;
  j["strain"] = s.strain;
  j["strain_skip"] = s.strain_skip;
  j["snapshots"] = s.snapshots;
  j["C"] = s.C;
  j["alpha"] = s.alpha;
  j["dt"] = s.dt == 0.0 ? nlohmann::json("auto") : nlohmann::json(s.dt);
  j["dt_factor"] = s.dt_factor;
  j["integrator"] = s.integrator_name();
  j["skin"] = s.skin;
  j["velocity_noise"] = s.velocity_noise;
  j["max_overlap"] = s.max_overlap;
  j["energy_tol"] = s.energy_tol;
  j["profiles"] = s.profiles;
  j["window"] = s.window;
  j["frame"] = s.frame;
  return j;
}

std::string canonical_string(const RunSpec& s) {
  nlohmann::json j = to_json(s);  // nlohmann::json objects keep keys sorted; doubles print round-trip exact
  j["engine_version"] = kEngineVersion;
  return j.dump();
}

std::string spec_hash(const RunSpec& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : canonical_string(s)) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace wetgran
