#include "wetgran/run_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "wetgran/run_limits.h"

namespace wetgran {

ValidationError::ValidationError(std::string field, std::string message, std::string allowed)
    : std::runtime_error(field + ": " + message + (allowed.empty() ? "" : " (allowed: " + allowed + ")")),
      field_(std::move(field)),
      allowed_(std::move(allowed)),
      detail_(message) {}

std::string format_number(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  std::string t = buf;  // "1e+06" -> "1e6", "1e-05" -> "1e-5"
  const auto e = t.find('e');
  if (e == std::string::npos) return t;
  std::string exp = t.substr(e + 1);
  const bool neg = exp[0] == '-';
  if (exp[0] == '+' || exp[0] == '-') exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return t.substr(0, e + 1) + (neg ? "-" : "") + exp;
}

bool FieldRange::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string FieldRange::text() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
}

namespace {

void check_range(const char* field, double v, const FieldRange& r) {
  if (!r.contains(v)) {
    char got[64];
    std::snprintf(got, sizeof got, "%.17g", v);
    throw ValidationError(field, std::string("value ") + got + " is out of range", r.text());
  }
}

// -0 and 0 are the same physics: keep one of them, so that the canonical text (and the run id) is one.
double canonical_zero(double v) { return v == 0.0 ? 0.0 : v; }

// Every accepted key, with a description of its allowed values for type errors.
const std::set<std::string>& known_keys() {
  static const std::set<std::string> keys = {
      "phi",  "eps",        "shear_rate",     "L",           "seed",       "strain",   "strain_skip",
      "snapshots", "C",     "alpha",          "dt",          "dt_factor",  "integrator", "skin",
      "velocity_noise",     "max_overlap",    "energy_tol",  "profiles",   "window",   "frame"};
  return keys;
}

double get_number(const nlohmann::json& j, const char* key, double def, const std::string& allowed) {
  if (!j.contains(key)) return def;
  const auto& v = j.at(key);
  if (!v.is_number()) throw ValidationError(key, "must be a number, got " + std::string(v.type_name()), allowed);
  return canonical_zero(v.get<double>());
}

bool get_bool(const nlohmann::json& j, const char* key, bool def) {
  if (!j.contains(key)) return def;
  const auto& v = j.at(key);
  if (!v.is_boolean()) throw ValidationError(key, "must be a boolean, got " + std::string(v.type_name()), "true, false");
  return v.get<bool>();
}

std::string dt_allowed() { return "\"auto\" or " + field_range::dt.text(); }
std::string seed_allowed() { return "integer [0, 2^53]"; }

}  // namespace

void RunSpec::validate() const {
  namespace r = field_range;
  check_range("phi", phi, r::phi);
  check_range("eps", eps, r::eps);
  check_range("shear_rate", shear_rate, r::shear_rate);
  check_range("L", L, r::L);
  check_range("strain", strain, r::strain);
  check_range("strain_skip", strain_skip, FieldRange{0.0, strain, false, true});
  check_range("snapshots", snapshots, r::snapshots);
  check_range("C", C, r::C);
  check_range("alpha", alpha, r::alpha);
  if (dt != 0.0) check_range("dt", dt, r::dt);
  check_range("dt_factor", dt_factor, r::dt_factor);
  check_range("skin", skin, r::skin);
  check_range("velocity_noise", velocity_noise, r::velocity_noise);
  check_range("max_overlap", max_overlap, r::max_overlap);
  check_range("energy_tol", energy_tol, r::energy_tol);
  if (seed > (std::uint64_t{1} << 53)) throw ValidationError("seed", "is too large", seed_allowed());
  validate_derived(*this);
}

RunSpec run_spec_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw ValidationError("(body)", "must be a JSON object", "object with fields phi, eps, ...");
  for (const auto& [key, _] : j.items()) {
    if (!known_keys().contains(key)) throw ValidationError(key, "is not a known run parameter", "see docs/result-format.md");
  }
  RunSpec s;
  s.phi = get_number(j, "phi", s.phi, field_range::phi.text());
  s.eps = get_number(j, "eps", s.eps, field_range::eps.text());
  s.shear_rate = get_number(j, "shear_rate", s.shear_rate, field_range::shear_rate.text());
  s.L = get_number(j, "L", s.L, field_range::L.text());
  if (j.contains("seed")) {
    const auto& v = j.at("seed");
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0))
      throw ValidationError("seed", "must be a non-negative integer", seed_allowed());
    s.seed = v.get<std::uint64_t>();
  }
  s.strain = get_number(j, "strain", s.strain, field_range::strain.text());
  s.strain_skip = get_number(j, "strain_skip", s.strain_skip, "[0, strain)");
  if (j.contains("snapshots")) {
    const auto& v = j.at("snapshots");
    const std::string allowed = field_range::snapshots.text();
    if (!v.is_number_integer()) throw ValidationError("snapshots", "must be an integer", allowed);
    const auto n = v.get<std::int64_t>();
    if (!field_range::snapshots.contains(static_cast<double>(n)))
      throw ValidationError("snapshots", "value " + std::to_string(n) + " is out of range", allowed);
    s.snapshots = static_cast<int>(n);
  }
  s.C = get_number(j, "C", s.C, field_range::C.text());
  s.alpha = get_number(j, "alpha", s.alpha, field_range::alpha.text());
  if (j.contains("dt")) {
    const auto& v = j.at("dt");
    if (v.is_string() && v.get<std::string>() == "auto") {
      s.dt = 0.0;
    } else if (v.is_number()) {
      s.dt = canonical_zero(v.get<double>());
      if (!(s.dt > 0.0)) throw ValidationError("dt", "must be positive or \"auto\"", dt_allowed());
    } else {
      throw ValidationError("dt", "must be a number or \"auto\"", dt_allowed());
    }
  }
  s.dt_factor = get_number(j, "dt_factor", s.dt_factor, field_range::dt_factor.text());
  if (j.contains("integrator")) {
    const auto& v = j.at("integrator");
    const std::string name = v.is_string() ? v.get<std::string>() : "";
    if (name == "gear5") s.integrator = Integrator::Gear5;
    else if (name == "verlet") s.integrator = Integrator::Verlet;
    else throw ValidationError("integrator", "unknown integrator " + v.dump(), "\"gear5\", \"verlet\"");
  }
  s.skin = get_number(j, "skin", s.skin, field_range::skin.text());
  s.velocity_noise = get_number(j, "velocity_noise", s.velocity_noise, field_range::velocity_noise.text());
  s.max_overlap = get_number(j, "max_overlap", s.max_overlap, field_range::max_overlap.text());
  s.energy_tol = get_number(j, "energy_tol", s.energy_tol, field_range::energy_tol.text());
  s.profiles = get_bool(j, "profiles", s.profiles);
  s.window = get_bool(j, "window", s.window);
  s.frame = get_bool(j, "frame", s.frame);
  s.validate();
  return s;
}

nlohmann::json to_json(const RunSpec& s) {
  nlohmann::json j;
  j["phi"] = canonical_zero(s.phi);
  j["eps"] = canonical_zero(s.eps);
  j["shear_rate"] = canonical_zero(s.shear_rate);
  j["L"] = canonical_zero(s.L);
  j["seed"] = s.seed;
  j["strain"] = canonical_zero(s.strain);
  j["strain_skip"] = canonical_zero(s.strain_skip);
  j["snapshots"] = s.snapshots;
  j["C"] = canonical_zero(s.C);
  j["alpha"] = canonical_zero(s.alpha);
  j["dt"] = s.dt == 0.0 ? nlohmann::json("auto") : nlohmann::json(canonical_zero(s.dt));
  j["dt_factor"] = canonical_zero(s.dt_factor);
  j["integrator"] = s.integrator_name();
  j["skin"] = canonical_zero(s.skin);
  j["velocity_noise"] = canonical_zero(s.velocity_noise);
  j["max_overlap"] = canonical_zero(s.max_overlap);
  j["energy_tol"] = canonical_zero(s.energy_tol);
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
