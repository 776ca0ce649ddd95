#include "wetgran/analysis/critical_force.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <cstdint>
#include <tuple>

#include "analysis/json_out.h"
#include "analysis/json_read.h"
#include "analysis/text.h"
#include "wetgran/units.h"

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

// Ramp rates in messages: the force unit per tau (units.h).
std::string rate_unit() { return std::string(units::kForceUnit) + "/tau"; }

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
  const std::string where = "ramp rate " + number(b.key) + " " + rate_unit() + ": ";
  for (const CosineDigest* d : b.runs) {
    if (d->never_flowed()) {
      ++e.never_flowed;
    } else if (!d->arrested) {
      ++e.not_arrested;
    } else if (d->arrest_time > d->ramp_time) {
      ++e.arrested_in_hold;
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
  if (e.arrested_in_hold > 0)
    warnings.push_back(where + runs_word(e.arrested_in_hold) +
                       " arrested after the ramp, in the hold at force_amplitude (the ramp ended above F_c); not used");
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
        warnings.push_back("ramp rates " + number(a.rate) + " and " + number(b.rate) + " " + rate_unit() +
                           " disagree: F_c = " +
                           number(a.F_c) + " +- " + number(a.F_c_err) + " and " + number(b.F_c) + " +- " +
                           number(b.F_c_err) + " differ by more than " + number(kDisagreement) +
                           " combined standard errors (F_c depends on the ramp rate: ramp slower)");
    }
}

// The bracket [F_low, F_high] of held runs (force, arrested) sorted by force: the largest force with an
// arrest, the smallest above it at which none arrested (NaN for a side no run gives).
struct Bracket {
  double low = SustainedForce::kNaN, high = SustainedForce::kNaN;
  bool closed() const { return std::isfinite(low) && std::isfinite(high); }
};

Bracket bracket(const std::vector<Bucket>& held) {
  const auto arrested = [](const CosineDigest* d) { return d->arrested; };
  Bracket b;
  for (const auto& f : held)
    if (std::any_of(f.runs.begin(), f.runs.end(), arrested)) b.low = f.key;
  for (const auto& f : held)
    if (!(f.key <= b.low) && std::none_of(f.runs.begin(), f.runs.end(), arrested)) {
      b.high = f.key;
      break;
    }
  return b;
}

// The runs held after a flowing start, bucketed by force (sorted), optionally only those of one seed.
std::vector<Bucket> held_buckets(std::span<const CosineDigest> runs, const std::uint64_t* seed = nullptr) {
  std::vector<Bucket> held;
  for (const auto& d : runs)
    if (d.ok() && d.held_after_flowing_start() && (!seed || d.seed == *seed)) add_to(held, d.force_amplitude, &d);
  sort_buckets(held);
  return held;
}

json strings_json(const std::vector<std::string>& v) {
  json out = json::array();
  for (const auto& s : v) out.push_back(s);
  return out;
}

}  // namespace

bool CriticalForce::has_F_c() const { return std::isfinite(F_c); }
bool SustainedForce::has_F_c() const { return std::isfinite(F_c); }

SustainedForce sustained_force(std::span<const CosineDigest> runs) {
  SustainedForce s;
  const std::vector<Bucket> held = held_buckets(runs);
  if (held.empty()) return s;
  const CosineDigest& any = *held.front().runs.front();
  for (const auto& b : held)
    for (const CosineDigest* d : b.runs) {
      ++s.runs;
      s.run_ids.push_back(d->id);
    }
  const Bracket all = bracket(held);
  s.F_low = all.low;
  s.F_high = all.high;
  s.nu_low = nu_of_force(s.F_low, any.L, any.eps);
  s.nu_high = nu_of_force(s.F_high, any.L, any.eps);
  if (!all.closed()) return s;
  s.F_c = (all.low + all.high) / 2;
  s.half_width = (all.high - all.low) / 2;

  std::vector<std::uint64_t> seeds;
  for (const auto& b : held)
    for (const CosineDigest* d : b.runs)
      if (std::find(seeds.begin(), seeds.end(), d->seed) == seeds.end()) seeds.push_back(d->seed);
  std::sort(seeds.begin(), seeds.end());
  std::vector<double> mids, halves;
  for (const std::uint64_t seed : seeds) {
    const Bracket own = bracket(held_buckets(runs, &seed));
    if (!own.closed()) continue;
    mids.push_back((own.low + own.high) / 2);
    halves.push_back((own.high - own.low) / 2);
  }
  s.seeds = static_cast<int>(mids.size());
  if (s.seeds < 2) {
    s.F_c_err = s.half_width;
    return s;
  }
  s.seed_err = mean_with_t_stderr(mids).err;
  s.half_width_mean = mean_with_stderr(halves).value;
  s.F_c_err = std::hypot(s.seed_err, s.half_width_mean);
  return s;
}

std::optional<std::string> missing_F_c_reason(const CriticalForce& c) {
  if (c.has_F_c()) return std::nullopt;
  const std::string held = c.sustained.runs == 0 ? "no run held after a flowing start"
                                                 : "the held runs do not bracket F_c (an arrest below a force at "
                                                   "which every run kept flowing)";
  return held + (c.ramps.empty() ? " and no decreasing-ramp runs" : " and no ramp run arrested after flowing") +
         ": F_c is not determined";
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
  return {{"force", std::string(units::kForceUnit) + " (per disk)"},
          {"rate", rate_unit()},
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

  std::vector<Bucket> ramp_buckets, rest_buckets, held;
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
      add_to(held, d.force_amplitude, &d);
    } else if (d.ramp_time > 0) {
      ++c.runs.unused;
    } else {
      ++c.runs.fixed_force;
      add_to(rest_buckets, d.force_amplitude, &d);
    }
  }
  sort_buckets(ramp_buckets);
  sort_buckets(rest_buckets);
  sort_buckets(held);

  if (c.runs.failed > 0)
    c.warnings.push_back(runs_word(c.runs.failed) + " did not finish with status ok and were not used");
  if (c.runs.unused > 0)
    c.warnings.push_back(runs_word(c.runs.unused) +
                         " have a ramp that does not decrease (force_start <= force_amplitude) and a hold shorter "
                         "than the ramp: neither a ramp reading nor a held force; not used");

  std::vector<std::vector<std::string>> ids(ramp_buckets.size());
  for (std::size_t i = 0; i < ramp_buckets.size(); ++i)
    c.ramps.push_back(ramp_entry(ramp_buckets[i], ids[i], c.warnings));
  for (const auto& b : rest_buckets) c.fixed_force.push_back(fixed_force_entry(b, "rest"));
  for (const auto& b : held) c.fixed_force.push_back(fixed_force_entry(b, "ramp"));

  // The ramp reading: the slowest ramp rate with an arrested run, the closest to a quasi-static decrease.
  const auto slowest = std::find_if(c.ramps.begin(), c.ramps.end(), [](const RampEntry& e) { return e.arrested > 0; });
  if (slowest != c.ramps.end()) {
    c.F_c_ramp = slowest->F_c;
    c.F_c_ramp_err = slowest->F_c_err;
    c.F_c_ramp_rate = slowest->rate;
  }
  warn_rate_dependence(c.ramps, c.warnings);
  c.sustained = sustained_force(runs);

  if (c.sustained.has_F_c()) {
    c.reading = kReadingSustained;
    c.F_c = c.sustained.F_c;
    c.F_c_err = c.sustained.F_c_err;
    c.runs_used = c.sustained.runs;
    c.run_ids = c.sustained.run_ids;
    if (c.sustained.seeds < 2)
      c.warnings.push_back("the held runs of fewer than 2 seeds bracket F_c on their own: the scatter between seeds "
                           "is not measured, F_c_err is the bracket's half-width");
  } else if (slowest != c.ramps.end()) {
    c.reading = kReadingRamp;
    c.F_c = c.F_c_ramp;
    c.F_c_err = c.F_c_ramp_err;
    c.runs_used = slowest->arrested;
    c.run_ids = ids[static_cast<std::size_t>(slowest - c.ramps.begin())];
    c.warnings.push_back("F_c is the ramp reading (no runs held after a flowing start bracket it): a quick "
                         "estimate, lower than the sustained force where the flow is hysteretic; not fitted for B");
    if (slowest->arrested < 2)
      c.warnings.push_back("F_c rests on one run (ramp rate " + number(slowest->rate) +
                           " " + rate_unit() +
                           "): no standard error across seeds; F_c_err, nu_cosine_err and ratio_err are null");
  } else {
    c.warnings.push_back(*missing_F_c_reason(c));
  }
  if (c.F_c_ramp < c.sustained.F_low)
    c.warnings.push_back("F_c_ramp = " + number(c.F_c_ramp) + " of the slowest ramp lies below sustained.F_low = " +
                         number(c.sustained.F_low) +
                         ", a force at which a run held after a ramp arrested: the ramps read the arrest while the "
                         "flow still decays (ramp slower)");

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

namespace {

// The numbers of the document's top level and of `sustained`, in the order they are written: the one list
// to_json and critical_force_from_json share. `required`: a number, never null.
struct NumberField {
  const char* name;
  double CriticalForce::*member;
  bool required = false;
};
const NumberField kNumbers[] = {
    {"phi", &CriticalForce::phi, true},   {"eps", &CriticalForce::eps, true},
    {"L", &CriticalForce::L, true},       {"F_c", &CriticalForce::F_c},
    {"F_c_err", &CriticalForce::F_c_err}, {"F_c_ramp", &CriticalForce::F_c_ramp},
    {"F_c_ramp_err", &CriticalForce::F_c_ramp_err}, {"F_c_ramp_rate", &CriticalForce::F_c_ramp_rate},
    {"nu_cosine", &CriticalForce::nu_cosine}, {"nu_cosine_err", &CriticalForce::nu_cosine_err},
    {"nu_theory", &CriticalForce::nu_theory}, {"nu_theory_err", &CriticalForce::nu_theory_err},
    {"nu_shear", &CriticalForce::nu_shear},   {"nu_shear_err", &CriticalForce::nu_shear_err},
    {"ratio", &CriticalForce::ratio},         {"ratio_err", &CriticalForce::ratio_err},
};
struct SustainedField {
  const char* name;
  double SustainedForce::*member;
};
const SustainedField kSustainedNumbers[] = {
    {"F_low", &SustainedForce::F_low},         {"F_high", &SustainedForce::F_high},
    {"nu_low", &SustainedForce::nu_low},       {"nu_high", &SustainedForce::nu_high},
    {"F_c", &SustainedForce::F_c},             {"F_c_err", &SustainedForce::F_c_err},
    {"half_width", &SustainedForce::half_width}, {"seed_err", &SustainedForce::seed_err},
    {"half_width_mean", &SustainedForce::half_width_mean},
};
const std::pair<const char*, int CriticalForceRunCounts::*> kRunCounts[] = {
    {"total", &CriticalForceRunCounts::total}, {"ok", &CriticalForceRunCounts::ok},
    {"failed", &CriticalForceRunCounts::failed}, {"ramp", &CriticalForceRunCounts::ramp},
    {"fixed_force", &CriticalForceRunCounts::fixed_force}, {"unused", &CriticalForceRunCounts::unused},
};

}  // namespace

json to_json(const CriticalForce& c) {
  json ramps = json::array();
  for (const auto& r : c.ramps)
    ramps.push_back({{"rate", num(r.rate)},
                     {"F_c", num(r.F_c)},
                     {"F_c_err", num(r.F_c_err)},
                     {"runs", r.runs},
                     {"arrested", r.arrested},
                     {"never_flowed", r.never_flowed},
                     {"not_arrested", r.not_arrested},
                     {"arrested_in_hold", r.arrested_in_hold}});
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
  doc["reading"] = c.reading;
  for (const auto& f : kNumbers) doc[f.name] = num(c.*f.member);
  doc["runs_used"] = c.runs_used;
  json counts;
  for (const auto& [name, member] : kRunCounts) counts[name] = c.runs.*member;
  doc["runs"] = std::move(counts);
  doc["run_ids"] = strings_json(c.run_ids);
  doc["ramps"] = std::move(ramps);
  doc["fixed_force"] = std::move(fixed);
  json sustained;
  for (const auto& f : kSustainedNumbers) sustained[f.name] = num(c.sustained.*f.member);
  sustained["seeds"] = c.sustained.seeds;
  sustained["runs"] = c.sustained.runs;
  sustained["run_ids"] = strings_json(c.sustained.run_ids);
  doc["sustained"] = std::move(sustained);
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
  c.reading = jr::string(j, "reading", top);
  if (c.reading != kReadingSustained && c.reading != kReadingRamp && c.reading != kReadingNone)
    throw ValidationError("reading", "must be \"sustained\", \"ramp\" or \"none\", got \"" + c.reading + "\"",
                          "\"sustained\", \"ramp\", \"none\"");
  for (const auto& f : kNumbers)
    c.*f.member = f.required ? jr::number(j, f.name, top) : jr::number_or_null(j, f.name, top);
  c.runs_used = jr::integer<int>(j, "runs_used", top);
  const json& runs = jr::object(j, "runs", top);
  for (const auto& [name, member] : kRunCounts) c.runs.*member = jr::integer<int>(runs, name, "runs");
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
    r.arrested_in_hold = jr::integer<int>(ramps[i], "arrested_in_hold", at);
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
  for (const auto& f : kSustainedNumbers) c.sustained.*f.member = jr::number_or_null(sustained, f.name, "sustained");
  c.sustained.seeds = jr::integer<int>(sustained, "seeds", "sustained");
  c.sustained.runs = jr::integer<int>(sustained, "runs", "sustained");
  c.sustained.run_ids = jr::strings(sustained, "run_ids", "sustained");
  c.warnings = jr::strings(j, "warnings", top);
  return c;
}

}  // namespace wetgran::analysis
