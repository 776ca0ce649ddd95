#include "wetgran/analysis/critical_force.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "analysis/json_out.h"
#include "analysis/json_read.h"
#include "analysis/text.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;
using text::number;
namespace jr = json_read;

namespace {

constexpr double kDisagreement = 2.0;  // ramp rates whose F_c differ by more combined standard errors warn

// Power balance at the arrest (docs/analysis.md): F_c = 8 eps nu / L, so nu_cosine = F_c L / (8 eps). The
// same factor scales the error.
double nu_of_force(double force, double L, double eps) { return force * L / (8 * eps); }

std::string describe(const PointKey& k) {
  return "phi = " + number(k.phi) + ", eps = " + number(k.eps) + ", L = " + number(k.L);
}

std::string runs_word(int n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

// The ok runs of one ramp rate, or of one fixed force, sorted by seed then id.
struct Bucket {
  double key = 0;  // rate or force
  std::vector<const CosineDigest*> runs;
};

void add_to(std::vector<Bucket>& buckets, double key, const CosineDigest* d) {
  auto it = std::find_if(buckets.begin(), buckets.end(), [&](const Bucket& b) { return same_value(b.key, key); });
  if (it == buckets.end()) {
    buckets.push_back({key, {}});
    it = std::prev(buckets.end());
  }
  it->runs.push_back(d);
}

void sort_buckets(std::vector<Bucket>& buckets) {
  std::sort(buckets.begin(), buckets.end(), [](const Bucket& a, const Bucket& b) { return a.key < b.key; });
  for (auto& b : buckets)
    std::stable_sort(b.runs.begin(), b.runs.end(), [](const CosineDigest* x, const CosineDigest* y) {
      return std::tie(x->seed, x->id) < std::tie(y->seed, y->id);
    });
}

// One ramp rate: F_c from the runs that arrested after flowing; the others counted and warned.
RampEntry ramp_entry(const Bucket& b, std::vector<std::string>& used_ids, std::vector<std::string>& warnings) {
  RampEntry e;
  e.rate = b.key;
  e.runs = static_cast<int>(b.runs.size());
  std::vector<double> forces;
  const std::string where = "ramp rate " + number(b.key) + " F_c/tau: ";
  for (const CosineDigest* d : b.runs) {
    if (d->never_flowed()) {
      ++e.never_flowed;
    } else if (!d->arrested) {
      ++e.not_arrested;
    } else {
      forces.push_back(d->arrest_force);
      used_ids.push_back(d->id);
    }
  }
  e.arrested = static_cast<int>(forces.size());
  const Estimate F = mean_with_stderr(forces);
  e.F_c = F.value;
  e.F_c_err = F.has_err() ? F.err : CriticalForce::kNaN;
  if (e.never_flowed > 0)
    warnings.push_back(where + runs_word(e.never_flowed) +
                       " never flowed (arrested at t = 0: force_start is below F_c); not used");
  if (e.not_arrested > 0)
    warnings.push_back(where + runs_word(e.not_arrested) +
                       " did not arrest before the end of the run (force_amplitude above F_c, or arrest_window "
                       "longer than the gaps between ruptures); not used");
  return e;
}

FixedForceEntry fixed_force_entry(const Bucket& b, const char* start) {
  FixedForceEntry e;
  e.start = start;
  e.force = b.key;
  e.runs = static_cast<int>(b.runs.size());
  std::vector<double> v;
  for (const CosineDigest* d : b.runs) {
    e.arrested += d->arrested;
    v.push_back(d->V_mean);
  }
  const Estimate V = mean_with_stderr(v);
  e.V_mean = V.value;
  e.V_mean_err = V.has_err() ? V.err : FixedForceEntry::kNaN;
  return e;
}

// Every pair of ramp rates whose F_c differ by more than kDisagreement combined standard errors.
void warn_rate_dependence(const std::vector<RampEntry>& ramps, std::vector<std::string>& warnings) {
  for (std::size_t i = 0; i < ramps.size(); ++i)
    for (std::size_t j = i + 1; j < ramps.size(); ++j) {
      const RampEntry &a = ramps[i], &b = ramps[j];
      const double combined = std::hypot(a.F_c_err, b.F_c_err);
      if (!std::isfinite(combined) || !std::isfinite(a.F_c) || !std::isfinite(b.F_c)) continue;
      if (std::abs(a.F_c - b.F_c) > kDisagreement * combined)
        warnings.push_back("ramp rates " + number(a.rate) + " and " + number(b.rate) + " F_c/tau disagree: F_c = " +
                           number(a.F_c) + " +- " + number(a.F_c_err) + " and " + number(b.F_c) + " +- " +
                           number(b.F_c_err) + " differ by more than " + number(kDisagreement) +
                           " combined standard errors (F_c depends on the ramp rate: ramp slower)");
    }
}

// The bracket of SustainedForce from the entries held after a ramp (sorted by force).
SustainedForce sustained_force(const std::vector<FixedForceEntry>& fixed, double L, double eps) {
  SustainedForce s;
  for (const auto& f : fixed)
    if (f.start == "ramp" && f.runs > 0 && f.arrested > 0) s.F_low = f.force;
  for (const auto& f : fixed)
    if (f.start == "ramp" && f.runs > 0 && f.arrested == 0 && !(f.force <= s.F_low)) {
      s.F_high = f.force;
      break;
    }
  s.nu_low = nu_of_force(s.F_low, L, eps);
  s.nu_high = nu_of_force(s.F_high, L, eps);
  return s;
}

json strings_json(const std::vector<std::string>& v) {
  json out = json::array();
  for (const auto& s : v) out.push_back(s);
  return out;
}

}  // namespace

bool CriticalForce::has_F_c() const { return std::isfinite(F_c); }

std::optional<std::string> missing_F_c_reason(const CriticalForce& c) {
  if (c.has_F_c()) return std::nullopt;
  return c.ramps.empty() ? "no decreasing-ramp runs: F_c is not determined"
                         : "no ramp run arrested after flowing: F_c is not determined";
}

std::optional<ShearNu> shear_nu(const Fit& fit) {
  if (!std::isfinite(fit.theory.nu_measured)) return std::nullopt;
  return ShearNu{fit.theory.nu_measured, fit.theory.nu_measured_err};
}

std::optional<ShearNu> shear_nu_of_runs(const std::vector<RunDigest>& runs, const FitOptions& opt,
                                        std::vector<std::string>& warnings) {
  if (runs.empty()) return std::nullopt;
  try {
    const Fit fit = fit_point(runs, opt);
    if (auto nu = shear_nu(fit)) return nu;
    warnings.push_back("nu_shear: the shear fit has no nu_measured (" +
                       fit.theory.nu_measured_note.value_or("not finite") + ")");
  } catch (const std::invalid_argument& e) {
    warnings.push_back(std::string("nu_shear: the shear runs of this point could not be fitted: ") + e.what());
  }
  return std::nullopt;
}

std::map<std::string, std::string> critical_force_units() {
  return {{"force", "F_c (per disk)"},
          {"rate", "F_c/tau"},
          {"V", "D/tau"},
          {"eps", "F_c D"},
          {"L", "D"},
          {"nu", "ruptures per disk per unit strain"}};
}

CriticalForce critical_force(std::span<const CosineDigest> runs, const std::optional<ShearNu>& shear,
                             const TheoryParams& theory) {
  if (runs.empty()) throw std::invalid_argument("critical_force: no cosine runs");
  const PointKey key{runs.front().phi, runs.front().eps, runs.front().L};
  for (const auto& d : runs)
    if (!key.matches(d))
      throw std::invalid_argument("critical_force: the runs span several points (" + describe(key) + " and " +
                                  describe(PointKey{d.phi, d.eps, d.L}) + "); take each (phi, eps, L) on its own");

  CriticalForce c;
  c.units = critical_force_units();
  c.phi = key.phi;
  c.eps = key.eps;
  c.L = key.L;
  c.runs.total = static_cast<int>(runs.size());

  std::vector<Bucket> ramp_buckets, rest_buckets, held_buckets;
  for (const auto& d : runs) {
    if (!d.ok()) {
      ++c.runs.failed;
      continue;
    }
    ++c.runs.ok;
    if (d.decreasing_ramp()) {
      ++c.runs.ramp;
      add_to(ramp_buckets, d.ramp_rate(), &d);
    } else if (d.held_after_ramp()) {
      ++c.runs.fixed_force;
      add_to(held_buckets, d.force_amplitude, &d);
    } else if (d.ramp_time > 0) {
      ++c.runs.unused;
    } else {
      ++c.runs.fixed_force;
      add_to(rest_buckets, d.force_amplitude, &d);
    }
  }
  sort_buckets(ramp_buckets);
  sort_buckets(rest_buckets);
  sort_buckets(held_buckets);

  if (c.runs.failed > 0)
    c.warnings.push_back(runs_word(c.runs.failed) + " did not finish with status ok and were not used");
  if (c.runs.unused > 0)
    c.warnings.push_back(runs_word(c.runs.unused) +
                         " have a ramp that does not decrease (force_start <= force_amplitude): only decreasing "
                         "ramps measure F_c; not used");

  std::vector<std::vector<std::string>> ids(ramp_buckets.size());
  for (std::size_t i = 0; i < ramp_buckets.size(); ++i)
    c.ramps.push_back(ramp_entry(ramp_buckets[i], ids[i], c.warnings));
  for (const auto& b : rest_buckets) c.fixed_force.push_back(fixed_force_entry(b, "rest"));
  for (const auto& b : held_buckets) c.fixed_force.push_back(fixed_force_entry(b, "ramp"));

  // F_c is that of the slowest ramp rate with an arrested run: the closest to a quasi-static decrease.
  const auto slowest = std::find_if(c.ramps.begin(), c.ramps.end(), [](const RampEntry& e) { return e.arrested > 0; });
  if (slowest == c.ramps.end()) {
    c.warnings.push_back(*missing_F_c_reason(c));
  } else {
    c.F_c = slowest->F_c;
    c.F_c_err = slowest->F_c_err;
    c.runs_used = slowest->arrested;
    c.run_ids = ids[static_cast<std::size_t>(slowest - c.ramps.begin())];
    if (slowest->arrested < 2)
      c.warnings.push_back("F_c rests on one run (ramp rate " + number(slowest->rate) +
                           " F_c/tau): no standard error across seeds; F_c_err, nu_cosine_err and ratio_err are null");
  }
  warn_rate_dependence(c.ramps, c.warnings);
  c.sustained = sustained_force(c.fixed_force, c.L, c.eps);
  if (c.F_c < c.sustained.F_low)
    c.warnings.push_back("F_c = " + number(c.F_c) + " of the slowest ramp lies below sustained.F_low = " +
                         number(c.sustained.F_low) +
                         ", a force at which a run held after a ramp arrested: the ramps read the arrest while the "
                         "flow still decays (ramp slower); sustained is the quasi-static reading");

  c.nu_cosine = nu_of_force(c.F_c, c.L, c.eps);
  c.nu_cosine_err = nu_of_force(c.F_c_err, c.L, c.eps);
  if (auto why = theory_domain_error(c.phi, c.eps, theory)) {
    c.warnings.push_back("nu_theory: " + *why);
  } else {
    c.nu_theory = nu_theory(c.phi, c.eps, theory);
    c.nu_theory_err = c.nu_theory * theory.B_err / theory.B;  // nu is proportional to B
  }

  if (shear) {
    c.nu_shear = shear->value;
    c.nu_shear_err = shear->err;
    if (c.nu_shear > 0) {
      // First-order propagation of the two independent relative errors.
      c.ratio = c.nu_cosine / c.nu_shear;
      c.ratio_err = std::hypot(c.nu_cosine_err / c.nu_shear, c.nu_cosine * c.nu_shear_err / (c.nu_shear * c.nu_shear));
    } else {
      c.warnings.push_back("nu_shear = " + number(c.nu_shear) + " is not positive: no ratio");
    }
  }
  return c;
}

json to_json(const CriticalForce& c) {
  json ramps = json::array();
  for (const auto& r : c.ramps)
    ramps.push_back({{"rate", num(r.rate)},
                     {"F_c", num(r.F_c)},
                     {"F_c_err", num(r.F_c_err)},
                     {"runs", r.runs},
                     {"arrested", r.arrested},
                     {"never_flowed", r.never_flowed},
                     {"not_arrested", r.not_arrested}});
  json fixed = json::array();
  for (const auto& f : c.fixed_force)
    fixed.push_back({{"start", f.start},
                     {"force", num(f.force)},
                     {"runs", f.runs},
                     {"arrested", f.arrested},
                     {"V_mean", num(f.V_mean)},
                     {"V_mean_err", num(f.V_mean_err)}});
  json doc;
  doc["schema_version"] = kCriticalForceSchemaVersion;
  doc["kind"] = kCriticalForceKind;
  doc["units"] = c.units;
  doc["phi"] = num(c.phi);
  doc["eps"] = num(c.eps);
  doc["L"] = num(c.L);
  doc["F_c"] = num(c.F_c);
  doc["F_c_err"] = num(c.F_c_err);
  doc["nu_cosine"] = num(c.nu_cosine);
  doc["nu_cosine_err"] = num(c.nu_cosine_err);
  doc["nu_theory"] = num(c.nu_theory);
  doc["nu_theory_err"] = num(c.nu_theory_err);
  doc["nu_shear"] = num(c.nu_shear);
  doc["nu_shear_err"] = num(c.nu_shear_err);
  doc["ratio"] = num(c.ratio);
  doc["ratio_err"] = num(c.ratio_err);
  doc["runs_used"] = c.runs_used;
  doc["runs"] = {{"total", c.runs.total},
                 {"ok", c.runs.ok},
                 {"failed", c.runs.failed},
                 {"ramp", c.runs.ramp},
                 {"fixed_force", c.runs.fixed_force},
                 {"unused", c.runs.unused}};
  doc["run_ids"] = strings_json(c.run_ids);
  doc["ramps"] = std::move(ramps);
  doc["fixed_force"] = std::move(fixed);
  doc["sustained"] = {{"F_low", num(c.sustained.F_low)},
                      {"F_high", num(c.sustained.F_high)},
                      {"nu_low", num(c.sustained.nu_low)},
                      {"nu_high", num(c.sustained.nu_high)}};
  doc["warnings"] = strings_json(c.warnings);
  return doc;
}

CriticalForce critical_force_from_json(const json& j) {
  const std::string top;
  jr::expect_integer(j, "schema_version", top, kCriticalForceSchemaVersion);
  jr::expect_string(j, "kind", top, kCriticalForceKind);
  CriticalForce c;
  const json& units = jr::object(j, "units", top);
  for (const auto& [k, v] : units.items()) c.units[k] = jr::string(units, k, "units");
  c.phi = jr::number(j, "phi", top);
  c.eps = jr::number(j, "eps", top);
  c.L = jr::number(j, "L", top);
  c.F_c = jr::number_or_null(j, "F_c", top);
  c.F_c_err = jr::number_or_null(j, "F_c_err", top);
  c.nu_cosine = jr::number_or_null(j, "nu_cosine", top);
  c.nu_cosine_err = jr::number_or_null(j, "nu_cosine_err", top);
  c.nu_theory = jr::number_or_null(j, "nu_theory", top);
  c.nu_theory_err = jr::number_or_null(j, "nu_theory_err", top);
  c.nu_shear = jr::number_or_null(j, "nu_shear", top);
  c.nu_shear_err = jr::number_or_null(j, "nu_shear_err", top);
  c.ratio = jr::number_or_null(j, "ratio", top);
  c.ratio_err = jr::number_or_null(j, "ratio_err", top);
  c.runs_used = jr::integer<int>(j, "runs_used", top);
  const json& runs = jr::object(j, "runs", top);
  c.runs.total = jr::integer<int>(runs, "total", "runs");
  c.runs.ok = jr::integer<int>(runs, "ok", "runs");
  c.runs.failed = jr::integer<int>(runs, "failed", "runs");
  c.runs.ramp = jr::integer<int>(runs, "ramp", "runs");
  c.runs.fixed_force = jr::integer<int>(runs, "fixed_force", "runs");
  c.runs.unused = jr::integer<int>(runs, "unused", "runs");
  c.run_ids = jr::strings(j, "run_ids", top);
  const json& ramps = jr::array(j, "ramps", top);
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const std::string at = jr::at(top, "ramps", i);
    RampEntry r;
    r.rate = jr::number(ramps[i], "rate", at);
    r.F_c = jr::number_or_null(ramps[i], "F_c", at);
    r.F_c_err = jr::number_or_null(ramps[i], "F_c_err", at);
    r.runs = jr::integer<int>(ramps[i], "runs", at);
    r.arrested = jr::integer<int>(ramps[i], "arrested", at);
    r.never_flowed = jr::integer<int>(ramps[i], "never_flowed", at);
    r.not_arrested = jr::integer<int>(ramps[i], "not_arrested", at);
    c.ramps.push_back(r);
  }
  const json& fixed = jr::array(j, "fixed_force", top);
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    const std::string at = jr::at(top, "fixed_force", i);
    FixedForceEntry f;
    f.start = jr::string(fixed[i], "start", at);
    f.force = jr::number(fixed[i], "force", at);
    f.runs = jr::integer<int>(fixed[i], "runs", at);
    f.arrested = jr::integer<int>(fixed[i], "arrested", at);
    f.V_mean = jr::number_or_null(fixed[i], "V_mean", at);
    f.V_mean_err = jr::number_or_null(fixed[i], "V_mean_err", at);
    c.fixed_force.push_back(f);
  }
  const json& sustained = jr::object(j, "sustained", top);
  c.sustained.F_low = jr::number_or_null(sustained, "F_low", "sustained");
  c.sustained.F_high = jr::number_or_null(sustained, "F_high", "sustained");
  c.sustained.nu_low = jr::number_or_null(sustained, "nu_low", "sustained");
  c.sustained.nu_high = jr::number_or_null(sustained, "nu_high", "sustained");
  c.warnings = jr::strings(j, "warnings", top);
  return c;
}

}  // namespace wetgran::analysis
