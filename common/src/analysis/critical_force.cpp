#include "wetgran/analysis/critical_force.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <cstdint>
#include <tuple>

#include "analysis/text.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

using nlohmann::json;
using text::number;

namespace {

constexpr double kDisagreement = 2.0;  // ramp rates whose F_c differ by more combined standard errors warn

// Power balance at the arrest (docs/analysis.md): F_c = 8 eps nu / L, so nu_cosine = F_c L / (8 eps). The
// same factor scales the error.
double nu_of_force(double force, double L, double eps) { return force * L / (8 * eps); }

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

}  // namespace

bool CriticalForce::has_F_c() const { return std::isfinite(F_c); }
bool SustainedForce::has_F_c() const { return std::isfinite(F_c); }

SustainedForce sustained_force(std::span<const CosineDigest> runs) {
  SustainedForce s;
  std::vector<CriticalHeldRun> held;
  const CosineDigest* any = nullptr;
  for (const auto& d : runs) {
    if (!d.ok() || !d.held_after_flowing_start()) continue;
    any = &d;
    ++s.runs;
    s.run_ids.push_back(d.id);
    CriticalHeldRun h;
    h.id = d.id;
    h.force = d.force_amplitude;
    h.seed = d.seed;
    h.hold = d.time - d.ramp_time;
    h.finished = h.ok = true;
    h.arrested = d.arrested;
    if (d.arrested) h.arrest_time = std::max(0.0, d.arrest_time - d.ramp_time);
    held.push_back(h);
  }
  if (held.empty()) return s;
  // The longest hold at which the runs bracket F_c; without one, the sides the longest hold gives.
  std::vector<double> holds;
  for (const auto& h : held) holds.push_back(h.hold);
  std::sort(holds.rbegin(), holds.rend());
  holds.erase(std::unique(holds.begin(), holds.end()), holds.end());
  CriticalEstimate e;
  for (const double h : holds)
    if ((e = held_estimate(held, held_forces_at(held, h, kSustainedArrestWindow), h, kSustainedArrestWindow))
            .defined)
      break;
  if (!e.defined) {
    s.hold = holds.front();
    const BracketEnds ends = bracket_ends(held_forces_at(held, s.hold, kSustainedArrestWindow));
    if (ends.lo) s.F_low = *ends.lo;
    if (ends.hi) s.F_high = *ends.hi;
  } else {
    s.hold = e.hold;
    s.F_low = e.lo;
    s.F_high = e.hi;
    s.F_c = e.F_c;
    s.F_c_err = e.F_c_err;
    s.half_width = e.half_width;
    s.seeds = e.seeds_used;
    if (e.seeds_used >= 2) s.seed_err = e.seed_err;
  }
  s.nu_low = nu_of_force(s.F_low, any->L, any->eps);
  s.nu_high = nu_of_force(s.F_high, any->L, any->eps);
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

namespace {

// The one (phi, eps, L) of the runs; throws std::invalid_argument when there are none or they span several.
PointKey single_point(std::span<const CosineDigest> runs) {
  if (runs.empty()) throw std::invalid_argument("critical_force: no cosine runs");
  const PointKey key{runs.front().phi, runs.front().eps, runs.front().L};
  for (const auto& d : runs)
    if (!key.matches(d))
      throw std::invalid_argument("critical_force: the runs span several points (" + key.text() + " and " +
                                  PointKey{d.phi, d.eps, d.L}.text() + "); take each (phi, eps, L) on its own");
  return key;
}

// The ok runs by what they measure: decreasing ramps by rate, fixed forces from rest and held after a ramp by
// force, each sorted (sort_buckets).
struct RunBuckets {
  std::vector<Bucket> ramp, rest, held;
};

// The runs sorted into their buckets, counted in `counts` (failed and unused runs only counted).
RunBuckets bucket_runs(std::span<const CosineDigest> runs, CriticalForceRunCounts& counts) {
  RunBuckets b;
  for (const auto& d : runs) {
    if (!d.ok()) {
      ++counts.failed;
      continue;
    }
    ++counts.ok;
    if (d.decreasing_ramp()) {
      ++counts.ramp;
      add_to(b.ramp, d.ramp_rate(), &d);
    } else if (d.held_after_ramp()) {
      ++counts.fixed_force;
      add_to(b.held, d.force_amplitude, &d);
    } else if (d.ramp_time > 0) {
      ++counts.unused;
    } else {
      ++counts.fixed_force;
      add_to(b.rest, d.force_amplitude, &d);
    }
  }
  sort_buckets(b.ramp);
  sort_buckets(b.rest);
  sort_buckets(b.held);
  return b;
}

void warn_unused_runs(const CriticalForceRunCounts& counts, std::vector<std::string>& warnings) {
  if (counts.failed > 0)
    warnings.push_back(runs_word(counts.failed) + " did not finish with status ok and were not used");
  if (counts.unused > 0)
    warnings.push_back(runs_word(counts.unused) +
                       " have a ramp that does not decrease (force_start <= force_amplitude) and a hold shorter "
                       "than the ramp: neither a ramp reading nor a held force; not used");
}

// F_c from the runs held after a flowing start, which bracket it.
void read_sustained(CriticalForce& c) {
  c.reading = Reading::Sustained;
  c.F_c = c.sustained.F_c;
  c.F_c_err = c.sustained.F_c_err;
  c.runs_used = c.sustained.runs;
  c.run_ids = c.sustained.run_ids;
  if (c.sustained.seeds < 2)
    c.warnings.push_back("the held runs of fewer than 2 seeds give F_c: the scatter between seeds is not "
                         "measured, F_c_err is the bracket's half-width");
}

// F_c from the slowest ramp with an arrested run (`slowest`, its runs' ids `ids`), when no held run brackets it.
void read_ramp(CriticalForce& c, const RampEntry& slowest, const std::vector<std::string>& ids) {
  c.reading = Reading::Ramp;
  c.F_c = c.F_c_ramp;
  c.F_c_err = c.F_c_ramp_err;
  c.runs_used = slowest.arrested;
  c.run_ids = ids;
  c.warnings.push_back("F_c is the ramp reading (no runs held after a flowing start bracket it): a quick "
                       "estimate, lower than the sustained force where the flow is hysteretic; not fitted for B");
  if (slowest.arrested < 2)
    c.warnings.push_back("F_c rests on one run (ramp rate " + number(slowest.rate) + " " + rate_unit() +
                         "): no standard error across seeds; F_c_err, nu_cosine_err and ratio_err are null");
}

// nu_cosine from F_c, nu_theory at the point, and nu_shear with the ratio when the shear measurement is given.
void add_nu(CriticalForce& c, const std::optional<ShearNu>& shear, const TheoryParams& theory) {
  c.nu_cosine = nu_of_force(c.F_c, c.L, c.eps);
  c.nu_cosine_err = nu_of_force(c.F_c_err, c.L, c.eps);
  if (auto why = theory_domain_error(c.phi, c.eps, theory)) {
    c.warnings.push_back("nu_theory: " + *why);
  } else {
    c.nu_theory = nu_theory(c.phi, c.eps, theory);
    c.nu_theory_err = c.nu_theory * theory.B_err / theory.B;  // nu is proportional to B
  }
  if (!shear) return;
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

}  // namespace

CriticalForce critical_force(std::span<const CosineDigest> runs, const std::optional<ShearNu>& shear,
                             const TheoryParams& theory) {
  const PointKey key = single_point(runs);
  CriticalForce c;
  c.units = critical_force_units();
  c.phi = key.phi;
  c.eps = key.eps;
  c.L = key.L;
  c.runs.total = static_cast<int>(runs.size());

  const RunBuckets buckets = bucket_runs(runs, c.runs);
  warn_unused_runs(c.runs, c.warnings);
  std::vector<std::vector<std::string>> ids(buckets.ramp.size());
  for (std::size_t i = 0; i < buckets.ramp.size(); ++i)
    c.ramps.push_back(ramp_entry(buckets.ramp[i], ids[i], c.warnings));
  for (const auto& b : buckets.rest) c.fixed_force.push_back(fixed_force_entry(b, "rest"));
  for (const auto& b : buckets.held) c.fixed_force.push_back(fixed_force_entry(b, "ramp"));

  // The ramp reading: the slowest ramp rate with an arrested run, the closest to a quasi-static decrease.
  const auto slowest = std::find_if(c.ramps.begin(), c.ramps.end(), [](const RampEntry& e) { return e.arrested > 0; });
  if (slowest != c.ramps.end()) {
    c.F_c_ramp = slowest->F_c;
    c.F_c_ramp_err = slowest->F_c_err;
    c.F_c_ramp_rate = slowest->rate;
  }
  warn_rate_dependence(c.ramps, c.warnings);
  c.sustained = sustained_force(runs);

  // The reading: the sustained force where held runs bracket it, else the ramp reading, else none.
  if (c.sustained.has_F_c())
    read_sustained(c);
  else if (slowest != c.ramps.end())
    read_ramp(c, *slowest, ids[static_cast<std::size_t>(slowest - c.ramps.begin())]);
  else
    c.warnings.push_back(*missing_F_c_reason(c));
  if (c.F_c_ramp < c.sustained.F_low)
    c.warnings.push_back("F_c_ramp = " + number(c.F_c_ramp) + " of the slowest ramp lies below sustained.F_low = " +
                         number(c.sustained.F_low) +
                         ", a force at which a run held after a ramp arrested: the ramps read the arrest while the "
                         "flow still decays (ramp slower)");

  add_nu(c, shear, theory);
  return c;
}

namespace {

using document::field;
using document::Null;

// Units of the document's numbers (the units map the document carries says the same).
const std::string kForce = units::kForceUnit;
const std::string kVelocity = std::string(units::kLengthUnit) + "/" + units::kTimeUnit;

}  // namespace

const document::Table<RampEntry>& document_table(document::Tag<RampEntry>) {
  static const document::Table<RampEntry> t{
      "",
      "the decreasing-ramp runs of one ramp rate",
      {field("rate", &RampEntry::rate, rate_unit(), "(force_start - force_amplitude) / ramp_time"),
       field("F_c", &RampEntry::F_c, kForce, "mean arrest_force of the arrested runs", Null::Allowed),
       field("F_c_err", &RampEntry::F_c_err, kForce, "its standard error across them", Null::Allowed),
       field("runs", &RampEntry::runs, "", "ok runs at this rate"),
       field("arrested", &RampEntry::arrested, "", "arrested after flowing, during the ramp: averaged"),
       field("never_flowed", &RampEntry::never_flowed, "", "arrested at t_a = 0"),
       field("not_arrested", &RampEntry::not_arrested, "", "still flowing at the end of the run"),
       field("arrested_in_hold", &RampEntry::arrested_in_hold, "",
             "arrested after the ramp, in the hold at force_amplitude: not averaged")}};
  return t;
}

const document::Table<FixedForceEntry>& document_table(document::Tag<FixedForceEntry>) {
  static const document::Table<FixedForceEntry> t{
      "",
      "the runs at one fixed force from one start",
      {document::choice("start", &FixedForceEntry::start, {"rest", "ramp"},
                        "rest: the force from t = 0 on a packing at rest; ramp: held after a ramp from force_start"),
       field("force", &FixedForceEntry::force, kForce, "force_amplitude"),
       field("runs", &FixedForceEntry::runs, "", "ok runs at this force"),
       field("arrested", &FixedForceEntry::arrested, "", "of them, arrested (at any t_a)"),
       field("V_mean", &FixedForceEntry::V_mean, kVelocity, "mean over the runs of summary.V_mean", Null::Allowed),
       field("V_mean_err", &FixedForceEntry::V_mean_err, kVelocity, "its standard error", Null::Allowed)}};
  return t;
}

const document::Table<SustainedForce>& document_table(document::Tag<SustainedForce>) {
  static const document::Table<SustainedForce> t{
      "",
      "the sustained reading from the runs held after a flowing start; null numbers where no held run gives them",
      {field("F_low", &SustainedForce::F_low, kForce,
             "highest held force below F_high at which most trajectories arrested by the hold", Null::Allowed),
       field("F_high", &SustainedForce::F_high, kForce,
             "lowest held force at which most trajectories kept flowing to the hold", Null::Allowed),
       field("nu_low", &SustainedForce::nu_low, units::kRuptureRateUnit, "F_low L / (8 eps)", Null::Allowed),
       field("nu_high", &SustainedForce::nu_high, units::kRuptureRateUnit, "F_high L / (8 eps)", Null::Allowed),
       field("F_c", &SustainedForce::F_c, kForce, "(F_low + F_high) / 2", Null::Allowed),
       field("F_c_err", &SustainedForce::F_c_err, kForce, "sqrt(half_width^2 + seed_err^2)", Null::Allowed),
       field("half_width", &SustainedForce::half_width, kForce, "(F_high - F_low) / 2", Null::Allowed),
       field("hold", &SustainedForce::hold, units::kTimeUnit, "the hold the bracket is read at", Null::Allowed),
       field("seeds", &SustainedForce::seeds, "", "seeds whose own held runs give a value (a bracket or one bound)"),
       field("seed_err", &SustainedForce::seed_err, kForce,
             "t-scaled standard error of the seeds' values (null with fewer than 2)", Null::Allowed),
       field("runs", &SustainedForce::runs, "", "held runs from a flowing start (ok)"),
       field("run_ids", &SustainedForce::run_ids, "", "their ids")}};
  return t;
}

const document::Table<CriticalForceRunCounts>& document_table(document::Tag<CriticalForceRunCounts>) {
  using C = CriticalForceRunCounts;
  static const document::Table<C> t{"",
                                    "the cosine runs given, by what they were used for",
                                    {field("total", &C::total, "", "digests given"),
                                     field("ok", &C::ok, "", "status ok"),
                                     field("failed", &C::failed, "", "not ok"),
                                     field("ramp", &C::ramp, "", "ok decreasing-ramp runs"),
                                     field("fixed_force", &C::fixed_force, "", "ok fixed-force and held runs"),
                                     field("unused", &C::unused, "", "ok ramps that neither decrease nor hold")}};
  return t;
}

const document::Table<CriticalForce>& document_table(document::Tag<CriticalForce>) {
  using C = CriticalForce;
  const std::string nu = units::kRuptureRateUnit;
  static const document::Table<C> t{
      "CriticalForce",
      "critical-force document (docs/analysis.md): null numbers are undefined",
      {document::constant<C>("schema_version", kCriticalForceSchemaVersion, "version of this document's form"),
       document::constant<C>("kind", kCriticalForceKind, "the document's kind"),
       field("units", &C::units, "", "kind of number -> its unit"),
       document::named("reading", &C::reading, kReadingNames,
                       "where F_c comes from: sustained (held runs bracket it; fitted for B), ramp (the slowest "
                       "decreasing ramp: a quick estimate, not fitted), none (F_c null)"),
       field("phi", &C::phi, "", "target packing fraction of the point"),
       field("eps", &C::eps, units::kEnergyUnit, "rupture energy of the point"),
       field("L", &C::L, units::kLengthUnit, "box size of the point"),
       field("F_c", &C::F_c, kForce, "critical force per disk: sustained.F_c, or F_c_ramp when reading is ramp",
             Null::Allowed),
       field("F_c_err", &C::F_c_err, kForce, "its error", Null::Allowed),
       field("F_c_ramp", &C::F_c_ramp, kForce, "the slowest ramp rate's mean arrest force: a quick estimate",
             Null::Allowed),
       field("F_c_ramp_err", &C::F_c_ramp_err, kForce, "standard error of F_c_ramp across its runs", Null::Allowed),
       field("F_c_ramp_rate", &C::F_c_ramp_rate, rate_unit(), "the ramp rate of F_c_ramp", Null::Allowed),
       field("nu_cosine", &C::nu_cosine, nu, "F_c L / (8 eps)", Null::Allowed),
       field("nu_cosine_err", &C::nu_cosine_err, nu, "its error", Null::Allowed),
       field("nu_theory", &C::nu_theory, nu, "the theory at the target phi", Null::Allowed),
       field("nu_theory_err", &C::nu_theory_err, nu, "B's uncertainty propagated (systematic)", Null::Allowed),
       field("nu_shear", &C::nu_shear, nu, "the shear fit's theory.nu_measured at the point", Null::Allowed),
       field("nu_shear_err", &C::nu_shear_err, nu, "its error", Null::Allowed),
       field("ratio", &C::ratio, "", "nu_cosine / nu_shear", Null::Allowed),
       field("ratio_err", &C::ratio_err, "", "its propagated error", Null::Allowed),
       field("runs_used", &C::runs_used, "", "runs of the reading"),
       field("runs", &C::runs, "", "the cosine runs given, by use"),
       field("run_ids", &C::run_ids, "", "ids of the runs of the reading"),
       field("ramps", &C::ramps, "", "per ramp rate, slowest first"),
       field("fixed_force", &C::fixed_force, "", "per start (rest, then ramp) and fixed force, smallest first"),
       field("sustained", &C::sustained, "", "the sustained reading"),
       field("warnings", &C::warnings, "", "sentences on what was left out or is uncertain")}};
  return t;
}

json to_json(const CriticalForce& c) { return document::write(c); }

CriticalForce critical_force_from_json(const json& j) { return document::read<CriticalForce>(j); }

}  // namespace wetgran::analysis
